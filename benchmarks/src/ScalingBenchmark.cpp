// Google Benchmark: how one planning call grows with the number of obstacles at constant density. The simulation
// with N = 10, 40, 100, 200 and 500 discs in a square of side 10 sqrt(N / 40) m (40 discs per 100 m^2, the default
// scenario's density), on 50 snapshots each (the robot at rest at the start, at the closed loop's first trial start
// times of seed 1). Three parts of an ST call are timed apart on the same snapshots: the front end (ST-FE), the back
// end (TrajectoryOptimizer::optimize on the front end's path, which is planned outside the timed region) and the
// whole call (ST). Each iteration is one call, cycling through the snapshots, under a 1 s budget so that no call is
// cut off. Counters: mean_ms, median_ms, p99_ms, max_ms and over_50ms (the fraction of calls over 50 ms). After the
// run, a table of the means per N, the ratio of the means at N = 500 and 40 (12.5 for linear growth), and the
// exponent b of a least-squares fit mean = a N^b over N. Build in Release.
#include <benchmark/benchmark.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "stplan/benchmarks/ScenarioSnapshot.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/optimization/TrajectoryOptimizer.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/scenarios/ScenarioCatalog.h"

#ifndef STPLAN_DATA_DIR
#define STPLAN_DATA_DIR "data"
#endif

namespace
{
using namespace stplan;
using optimization::TrajectoryOptimizer;

constexpr int SNAPSHOTS = 50;
constexpr double BUDGET_S = 1.0;

/** The mean time per call of each part at each N, for the fit printed after the run. */
std::map<std::string, std::map<int, double>> &means()
{
    static std::map<std::string, std::map<int, double>> table;
    return table;
}

scenarios::Scenario simulationWith(int obstacles)
{
    scenarios::ScenarioOptions options;
    options.overrides["obstacles"] = std::to_string(obstacles);
    char size[32];
    std::snprintf(size, sizeof(size), "%.6f", 10.0 * std::sqrt(obstacles / 40.0));
    options.overrides["size"] = size;
    return scenarios::ScenarioCatalog(STPLAN_DATA_DIR).load("sim", options);
}

/** The counters of a part's call times, and its mean kept for the fit. */
void report(benchmark::State &state, const std::string &part, std::vector<double> ms)
{
    if (ms.empty())
        return;
    std::sort(ms.begin(), ms.end());
    const double n = static_cast<double>(ms.size());
    const double mean = std::accumulate(ms.begin(), ms.end(), 0.0) / n;
    state.counters["mean_ms"] = mean;
    state.counters["median_ms"] = ms[ms.size() / 2];
    state.counters["p99_ms"] = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
    state.counters["max_ms"] = ms.back();
    state.counters["over_50ms"] =
        static_cast<double>(std::count_if(ms.begin(), ms.end(), [](double x) { return x > 50.0; })) / n;
    means()[part][static_cast<int>(state.range(0))] = mean;
}

double msSince(std::chrono::steady_clock::time_point begin)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
}

/** One planner's call (ST-FE or ST) on each snapshot in turn. */
void planAtScale(benchmark::State &state, const std::string &plannerName)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const scenarios::Scenario scenario = simulationWith(static_cast<int>(state.range(0)));
    const auto snapshots = benchmarks::drawSnapshots(scenario, SNAPSHOTS, 1);
    ext::StateTimeSetup setup(scenario.world.boundary(), scenario.limits);
    const auto planner = planners::PlannerRegistry::withDefaults().create(plannerName, setup.getSpaceInformation());
    setup.setPlanner(planner);
    std::vector<double> ms;
    std::size_t i = 0;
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
        benchmark::DoNotOptimize(planner->solve(ompl::base::timedPlannerTerminationCondition(BUDGET_S)));
        ms.push_back(msSince(begin));
    }
    report(state, plannerName, std::move(ms));
}

/** The back end alone on the front end's path of each snapshot in turn. */
void optimizeAtScale(benchmark::State &state)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const scenarios::Scenario scenario = simulationWith(static_cast<int>(state.range(0)));
    ext::StateTimeSetup setup(scenario.world.boundary(), scenario.limits);
    const auto inputs =
        benchmarks::planSnapshots(setup, benchmarks::drawSnapshots(scenario, SNAPSHOTS, 1), "ST-FE", BUDGET_S);
    if (inputs.empty())
    {
        state.SkipWithError("the front end found no path on any snapshot");
        return;
    }
    const TrajectoryOptimizer optimizer;
    ompl::geometric::PathGeometric output(setup.getSpaceInformation());
    std::vector<double> ms;
    std::size_t i = 0;
    for (auto _ : state)
    {
        const benchmarks::PlannedSnapshot &input = inputs[i++ % inputs.size()];
        state.PauseTiming();
        setup.setObstacles(input.snapshot.obstacles);
        setup.setQuery(input.snapshot.start, {0.0, 0.0}, input.snapshot.time, input.snapshot.goal);
        TrajectoryOptimizer::Query query;
        query.path = input.path.get();
        query.endCondition = input.exact ? TrajectoryOptimizer::EndCondition::HOLD_EXACTLY
                                         : TrajectoryOptimizer::EndCondition::HOLD_SOFTLY;
        query.goal = setup.getProblemDefinition()->getGoal().get();
        state.ResumeTiming();
        const auto begin = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(optimizer.optimize(query, *setup.getEnvironment(),
                                                    ompl::base::timedPlannerTerminationCondition(BUDGET_S), &output));
        ms.push_back(msSince(begin));
    }
    report(state, "TESDF", std::move(ms));
}

void obstacleCounts(benchmark::internal::Benchmark *benchmark)
{
    benchmark->ArgName("obstacles")->Arg(10)->Arg(40)->Arg(100)->Arg(200)->Arg(500);
}

/** The exponent b of the least-squares line log(mean) = log(a) + b log(N). */
double fittedExponent(const std::map<int, double> &byN)
{
    double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
    const double n = static_cast<double>(byN.size());
    for (const auto &[obstacles, mean] : byN)
    {
        const double x = std::log(static_cast<double>(obstacles));
        const double y = std::log(mean);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}
}  // namespace

BENCHMARK_CAPTURE(planAtScale, front_end, std::string("ST-FE"))
    ->Apply(obstacleCounts)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(100);
BENCHMARK(optimizeAtScale)
    ->Name("optimizeAtScale/back_end")
    ->Apply(obstacleCounts)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(100);
BENCHMARK_CAPTURE(planAtScale, st_call, std::string("ST"))
    ->Apply(obstacleCounts)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(100);

int main(int argc, char **argv)
{
    benchmark::Initialize(&argc, argv);
#ifdef NDEBUG
    benchmark::AddCustomContext("stplan_build_type", "Release (NDEBUG)");
#else
    benchmark::AddCustomContext("stplan_build_type", "not Release: timings are not representative");
#endif
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    std::printf("\nmean ms per call at constant density (40 discs per 100 m^2)\n%-8s", "part");
    const auto &table = means();
    if (table.empty())
        return 0;
    for (const auto &[obstacles, mean] : table.begin()->second)
        std::printf(" %9s", ("N=" + std::to_string(obstacles)).c_str());
    std::printf("  %9s %9s\n", "500/40", "exponent");
    for (const auto &[part, byN] : table)
    {
        std::printf("%-8s", part.c_str());
        for (const auto &[obstacles, mean] : byN)
            std::printf(" %9.3f", mean);
        const double ratio = byN.count(500) && byN.count(40) ? byN.at(500) / byN.at(40) : 0.0;
        std::printf("  %9.2f %9.2f\n", ratio, byN.size() >= 2 ? fittedExponent(byN) : 0.0);
    }
    std::printf(
        "(500/40: the mean at N = 500 over the mean at N = 40, linear growth is 12.5; exponent: the least-squares "
        "slope of log mean on log N)\n");
    return 0;
}
