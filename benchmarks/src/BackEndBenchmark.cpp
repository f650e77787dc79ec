// Google Benchmark: one back-end solve (the Timed-ESDF MAP optimizer, TrajectoryOptimizer::optimize, including its
// re-validation) on ST-FE paths of snapshots of the densest sequences, students001 and students003 (about 50
// pedestrians), and of the simulation. The snapshots are the front-end benchmark's: the robot at rest at the start at
// the first trial start times of seed 1. The front end runs once per snapshot outside the timed region; each
// iteration then optimizes one snapshot's path, cycling through them. The counter median_ms is the median over all
// solves of the wall-clock time of one solve (build_ms, solve_ms, validate_ms, linear_solve_ms: means of its parts;
// iterations, jacobian_evaluations, residual_blocks: means per solve); the argument selects the minimizer (0 the
// default, stplan's ChainLevenbergMarquardt; 1, 2, 3 ceres::Solve with Eigen's, SuiteSparse's, CXSparse's sparse
// Cholesky). The paper reports 15 ms on average for its back end on these two sequences. Build in Release.
#include <benchmark/benchmark.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "stplan/benchmarks/ScenarioSnapshot.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/optimization/TrajectoryOptimizer.h"
#include "stplan/scenarios/ScenarioCatalog.h"

#ifndef STPLAN_DATA_DIR
#define STPLAN_DATA_DIR "data"
#endif

namespace
{
using namespace stplan;
using optimization::TrajectoryOptimizer;

void optimizeSnapshots(benchmark::State &state, const std::string &scenarioName, TrajectoryOptimizer::Options options)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    // 0: the default minimizer (CHAIN); 1, 2, 3: ceres::Solve with Eigen's, SuiteSparse's, CXSparse's Cholesky.
    if (state.range(0) > 0)
    {
        options.solver = TrajectoryOptimizer::Solver::CERES;
        options.linearSolver = static_cast<TrajectoryOptimizer::LinearSolver>(state.range(0) - 1);
    }
    const scenarios::ScenarioCatalog catalog(STPLAN_DATA_DIR);
    const scenarios::Scenario scenario = catalog.load(scenarioName);
    ext::StateTimeSetup setup(scenario.world.boundary(), scenario.limits);
    const auto inputs = benchmarks::planSnapshots(setup, benchmarks::drawSnapshots(scenario, 50, 1), "ST-FE", 1.0);
    if (inputs.empty())
    {
        state.SkipWithError("the front end found no path on any snapshot");
        return;
    }
    const TrajectoryOptimizer optimizer(options);
    std::vector<double> ms;
    std::size_t i = 0;
    std::size_t fallbacks = 0;
    std::size_t states = 0;
    double iterations = 0.0;
    double buildMs = 0.0;
    double solveMs = 0.0;
    double validateMs = 0.0;
    double residualBlocks = 0.0;
    double jacobianEvaluations = 0.0;
    double linearSolveMs = 0.0;
    ompl::geometric::PathGeometric output(setup.getSpaceInformation());
    for (auto _ : state)
    {
        const benchmarks::PlannedSnapshot &input = inputs[i++ % inputs.size()];
        state.PauseTiming();
        setup.setObstacles(input.snapshot.obstacles);  // what the re-validation checks against
        setup.setQuery(input.snapshot.start, {0.0, 0.0}, input.snapshot.time, input.snapshot.goal);
        TrajectoryOptimizer::Query query;
        query.path = input.path.get();
        query.endCondition = input.exact ? TrajectoryOptimizer::EndCondition::HOLD_EXACTLY
                                         : TrajectoryOptimizer::EndCondition::HOLD_SOFTLY;
        query.goal = setup.getProblemDefinition()->getGoal().get();
        state.ResumeTiming();
        const auto begin = std::chrono::steady_clock::now();
        const auto summary =
            optimizer.optimize(query, *setup.getEnvironment(), ompl::base::plannerNonTerminatingCondition(), &output);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count());
        benchmark::DoNotOptimize(summary.finalCost);
        fallbacks += summary.fellBack ? 1 : 0;
        states += summary.supportStates;
        iterations += summary.iterations;
        buildMs += summary.buildMs;
        solveMs += summary.solveMs;
        validateMs += summary.validateMs;
        residualBlocks += static_cast<double>(summary.residualBlocks);
        jacobianEvaluations += summary.jacobianEvaluations;
        linearSolveMs += summary.linearSolveMs;
    }
    std::sort(ms.begin(), ms.end());
    const double n = static_cast<double>(ms.size());
    state.counters["median_ms"] = ms.empty() ? 0.0 : ms[ms.size() / 2];
    state.counters["p95_ms"] = ms.empty() ? 0.0 : ms[std::min(ms.size() - 1, ms.size() * 95 / 100)];
    state.counters["fallback_fraction"] = ms.empty() ? 0.0 : static_cast<double>(fallbacks) / n;
    state.counters["states"] = ms.empty() ? 0.0 : static_cast<double>(states) / n;
    state.counters["iterations"] = ms.empty() ? 0.0 : iterations / n;
    state.counters["build_ms"] = ms.empty() ? 0.0 : buildMs / n;
    state.counters["solve_ms"] = ms.empty() ? 0.0 : solveMs / n;
    state.counters["validate_ms"] = ms.empty() ? 0.0 : validateMs / n;
    state.counters["residual_blocks"] = ms.empty() ? 0.0 : residualBlocks / n;
    state.counters["jacobian_evaluations"] = ms.empty() ? 0.0 : jacobianEvaluations / n;
    state.counters["linear_solve_ms"] = ms.empty() ? 0.0 : linearSolveMs / n;
}

TrajectoryOptimizer::Options gridField()
{
    TrajectoryOptimizer::Options options;
    options.field = TrajectoryOptimizer::Field::GRID;
    return options;
}

/** The chain minimizer and Ceres with its three sparse solvers. */
void solvers(benchmark::internal::Benchmark *benchmark)
{
    benchmark->ArgName("solver")->Arg(0)->Arg(1)->Arg(2)->Arg(3);
}
}  // namespace

BENCHMARK_CAPTURE(optimizeSnapshots, students001, std::string("students001"), TrajectoryOptimizer::Options())
    ->Apply(solvers)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(200);
BENCHMARK_CAPTURE(optimizeSnapshots, students003, std::string("students003"), TrajectoryOptimizer::Options())
    ->Apply(solvers)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(200);
BENCHMARK_CAPTURE(optimizeSnapshots, sim, std::string("sim"), TrajectoryOptimizer::Options())
    ->ArgName("solver")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(200);
BENCHMARK_CAPTURE(optimizeSnapshots, students003_grid, std::string("students003"), gridField())
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(50);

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
    return 0;
}
