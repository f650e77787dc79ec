#include "stplan/benchmarks/ScenarioSnapshot.h"

#include "stplan/benchmarks/ClosedLoopRunner.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/world/ConstantVelocityPredictor.h"

namespace stplan::benchmarks
{
std::vector<ScenarioSnapshot> drawSnapshots(const scenarios::Scenario &scenario, int count, std::uint64_t seed,
                                            bool oracle)
{
    const planners::PlannerRegistry registry;
    const ClosedLoopRunner runner(scenario, registry, EvalOptions());
    const world::ConstantVelocityPredictor predictor;
    std::vector<ScenarioSnapshot> snapshots;
    snapshots.reserve(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i)
    {
        ScenarioSnapshot snapshot;
        snapshot.time = runner.drawStartTime(ClosedLoopRunner::trialSeed(seed, i));
        snapshot.start = scenario.start;
        snapshot.goal = scenario.goal;
        snapshot.obstacles = oracle ? scenario.world.groundTruthWindow(snapshot.time, snapshot.time + 40.0)
                                    : predictor.predict(scenario.world.observe(snapshot.time));
        snapshots.push_back(std::move(snapshot));
    }
    return snapshots;
}

std::vector<PlannedSnapshot> planSnapshots(ext::StateTimeSetup &setup, const std::vector<ScenarioSnapshot> &snapshots,
                                           const std::string &plannerName, double budget)
{
    const auto registry = planners::PlannerRegistry::withDefaults();
    std::vector<PlannedSnapshot> planned;
    for (const auto &snapshot : snapshots)
    {
        setup.setObstacles(snapshot.obstacles);
        setup.setQuery(snapshot.start, {0.0, 0.0}, snapshot.time, snapshot.goal);
        const auto planner = registry.create(plannerName, setup.getSpaceInformation());
        planner->setProblemDefinition(setup.getProblemDefinition());
        const auto status = planner->solve(ompl::base::timedPlannerTerminationCondition(budget));
        if (status != ompl::base::PlannerStatus::EXACT_SOLUTION &&
            status != ompl::base::PlannerStatus::APPROXIMATE_SOLUTION)
            continue;
        const auto *path = setup.getProblemDefinition()->getSolutionPath()->as<ompl::geometric::PathGeometric>();
        planned.push_back({snapshot, std::make_shared<ompl::geometric::PathGeometric>(*path),
                           status == ompl::base::PlannerStatus::EXACT_SOLUTION});
    }
    return planned;
}
}  // namespace stplan::benchmarks
