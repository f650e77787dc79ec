// Google Benchmark: one ST-FE planning call on snapshots of the densest sequences (students001, students003, about
// 50 pedestrians) and of the simulation. Each iteration plans one snapshot, cycling through 50 of them; the counter
// median_ms is the median over all calls of the wall-clock time of one call. Build in Release.
#include <benchmark/benchmark.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "stplan/benchmarks/ScenarioSnapshot.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/scenarios/ScenarioCatalog.h"

#ifndef STPLAN_DATA_DIR
#define STPLAN_DATA_DIR "data"
#endif

namespace
{
using namespace stplan;

void planSnapshots(benchmark::State &state, const std::string &scenarioName, const std::string &plannerName)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const scenarios::ScenarioCatalog catalog(STPLAN_DATA_DIR);
    const scenarios::Scenario scenario = catalog.load(scenarioName);
    const auto snapshots = benchmarks::drawSnapshots(scenario, 50, 1);
    ext::StateTimeSetup setup(scenario.world.boundary(), scenario.limits);
    const auto registry = planners::PlannerRegistry::withDefaults();
    const auto planner = registry.create(plannerName, setup.getSpaceInformation());
    setup.setPlanner(planner);
    std::vector<double> ms;
    std::size_t i = 0;
    std::size_t exact = 0;
    for (auto _ : state)
    {
        const auto &snapshot = snapshots[i++ % snapshots.size()];
        state.PauseTiming();
        setup.setObstacles(snapshot.obstacles);
        setup.setQuery(snapshot.start, {0.0, 0.0}, snapshot.time, snapshot.goal);
        planner->clear();
        planner->setProblemDefinition(setup.getProblemDefinition());
        state.ResumeTiming();
        const auto begin = std::chrono::steady_clock::now();
        const auto status = planner->solve(ompl::base::timedPlannerTerminationCondition(1.0));
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count());
        benchmark::DoNotOptimize(status);
        exact += status == ompl::base::PlannerStatus::EXACT_SOLUTION ? 1 : 0;
    }
    std::sort(ms.begin(), ms.end());
    state.counters["median_ms"] = ms.empty() ? 0.0 : ms[ms.size() / 2];
    state.counters["p95_ms"] = ms.empty() ? 0.0 : ms[std::min(ms.size() - 1, ms.size() * 95 / 100)];
    state.counters["exact_fraction"] = ms.empty() ? 0.0 : static_cast<double>(exact) / ms.size();
}
}  // namespace

BENCHMARK_CAPTURE(planSnapshots, students001, std::string("students001"), std::string("ST-FE"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(500);
BENCHMARK_CAPTURE(planSnapshots, students003, std::string("students003"), std::string("ST-FE"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(500);
BENCHMARK_CAPTURE(planSnapshots, sim, std::string("sim"), std::string("ST-FE"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(500);

BENCHMARK_MAIN();
