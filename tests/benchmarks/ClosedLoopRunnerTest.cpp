#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>

#include <sstream>

#include "stplan/benchmarks/ClosedLoopRunner.h"
#include "stplan/benchmarks/EvalReport.h"
#include "stplan/ompl_ext/SelfValidatingPlanner.h"
#include "stplan/ompl_ext/StateTimeValidityChecker.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/scenarios/YamlScenarioReader.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

using namespace stplan;
using stplan::benchmarks::ClosedLoopRunner;
using stplan::benchmarks::EvalOptions;
using stplan::benchmarks::Outcome;

namespace
{
scenarios::Scenario emptySquare()
{
    scenarios::Scenario scenario{
        "empty",    world::World(world::WorkspaceBoundary::rectangle({0, 0}, {10, 10}), world::MovingObstacles()),
        {0.0, 0.0}, {0.0, 0.0},
        {},         0.0,
        0.0,        "empty square",
        {}};
    scenario.start = {0.0, 5.0};
    scenario.goal = {10.0, 5.0};
    scenario.limits = {1.8, 0.3};
    return scenario;
}
}  // namespace

TEST(ClosedLoopRunner, EmptyWorldReachesTheGoalInTheShortestTime)
{
    const scenarios::Scenario scenario = emptySquare();
    const auto registry = planners::PlannerRegistry::withDefaults();
    const ClosedLoopRunner runner(scenario, registry, EvalOptions());
    const auto result = runner.runTrial("Straight", 0, 1);
    EXPECT_TRUE(result.success);
    EXPECT_EQ(result.outcome, Outcome::GOAL);
    // Within 0.3 m of the goal after 9.7 m at 1.8 m/s.
    EXPECT_NEAR(result.timeCost, 9.7 / 1.8, 1e-6);
    EXPECT_NEAR(result.pathLength, 9.7, 1e-6);
    EXPECT_TRUE(std::isinf(result.minClearance));
    // One jump from rest to 1.8 m/s in the first cycle: (1.8 / 0.1)^2 once over the cycles.
    const double cycles = static_cast<double>(result.planMs.size());
    EXPECT_NEAR(result.meanSquaredAcceleration, 18.0 * 18.0 / cycles, 1e-6);
}

TEST(ClosedLoopRunner, TheFirstTrialsRecordEveryPlanningCallsPlan)
{
    // plans.csv's source: one plan per planning call, made at the robot's state then and executed (realtime off),
    // for trials 0-2 only.
    const scenarios::Scenario scenario = emptySquare();
    const auto registry = planners::PlannerRegistry::withDefaults();
    const ClosedLoopRunner runner(scenario, registry, EvalOptions());
    const auto first = runner.runTrial("Straight", 0, 1);
    ASSERT_EQ(first.plans.size(), first.planMs.size());
    ASSERT_GE(first.plans.size(), 50u);
    for (std::size_t k = 0; k < first.plans.size(); ++k)
    {
        const auto &plan = first.plans[k];
        EXPECT_TRUE(plan.used) << k;
        EXPECT_NEAR(plan.time, first.startTime + 0.1 * static_cast<double>(k), 1e-9) << k;
        ASSERT_GE(plan.waypoints.size(), 2u) << k;
        // It starts where the robot was then (on its executed path) and moves forward in time to the goal.
        EXPECT_NEAR(plan.waypoints.front().z(), plan.time, 1e-9) << k;
        EXPECT_LT((plan.waypoints.front().head<2>() - first.executed[k].head<2>()).norm(), 1e-9) << k;
        for (std::size_t i = 1; i < plan.waypoints.size(); ++i)
            EXPECT_GT(plan.waypoints[i].z(), plan.waypoints[i - 1].z()) << k << " " << i;
        EXPECT_LT((plan.waypoints.back().head<2>() - scenario.goal).norm(), 0.31) << k;
    }
    EXPECT_TRUE(runner.runTrial("Straight", 3, 1).plans.empty());

    // recorded_trials moves the bound: 0 records none, 5 records trial 4 too.
    EvalOptions none;
    none.recordedTrials = 0.0;
    EXPECT_TRUE(ClosedLoopRunner(scenario, registry, none).runTrial("Straight", 0, 1).plans.empty());
    EvalOptions five;
    five.recordedTrials = 5.0;
    const ClosedLoopRunner recordingFive(scenario, registry, five);
    const auto fifth = recordingFive.runTrial("Straight", 4, 1);
    EXPECT_EQ(fifth.plans.size(), fifth.planMs.size());
    EXPECT_TRUE(recordingFive.runTrial("Straight", 5, 1).plans.empty());
}

namespace
{
/** A pedestrian stands beside the robot's line, then steps onto it within one control period: at 10 Hz the
    constant-velocity prediction cannot see it coming. */
scenarios::Scenario suddenStep()
{
    world::ObstacleTrack walker(7, 0.3);
    walker.addSample(0.0, {5.0, 6.0});
    walker.addSample(2.7, {5.0, 6.0});
    walker.addSample(2.75, {5.0, 5.0});
    walker.addSample(40.0, {5.0, 5.0});
    scenarios::Scenario scenario = emptySquare();
    scenario.world =
        world::World(world::WorkspaceBoundary::rectangle({0, 0}, {10, 10}), world::MovingObstacles({walker}));
    return scenario;
}
}  // namespace

TEST(ClosedLoopRunner, AnUnpredictedStepIsScoredAsACollision)
{
    const scenarios::Scenario scenario = suddenStep();
    const auto registry = planners::PlannerRegistry::withDefaults();
    const auto result = ClosedLoopRunner(scenario, registry, EvalOptions()).runTrial("Straight", 0, 1);
    EXPECT_FALSE(result.success);
    EXPECT_EQ(result.outcome, Outcome::COLLISION);
    EXPECT_DOUBLE_EQ(result.timeCost, 30.0);
    EXPECT_LE(result.minClearance, 1e-9);
    // The robot was at x = 1.8 * 2.7 = 4.86 when the step began; contact came before x = 4.95.
    EXPECT_GT(result.pathLength, 4.86);
    EXPECT_LT(result.pathLength, 4.95);
}

namespace
{
/** A planner that only looks: it records where its environment puts obstacle 0 one second after the start, then
    gives up (so the trial ends after one planning call). */
class LookingPlanner : public ompl::base::Planner
{
public:
    LookingPlanner(const ompl::base::SpaceInformationPtr &si, std::vector<Eigen::Vector2d> *seen)
        : ompl::base::Planner(si, "Looking"), seen_(seen)
    {
    }
    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &) override
    {
        const auto checker =
            std::dynamic_pointer_cast<const ext::StateTimeValidityChecker>(si_->getStateValidityChecker());
        const double t = pdef_->getStartState(0)->as<spaces::StateTimeSpace::StateType>()->time();
        Eigen::Vector2d p(NAN, NAN);
        checker->getEnvironment()->obstacles().tracks().at(0).positionAt(t + 1.0, &p);
        seen_->push_back(p);
        return ompl::base::PlannerStatus::ABORT;
    }

private:
    std::vector<Eigen::Vector2d> *seen_;
};
}  // namespace

TEST(ClosedLoopRunner, OracleGivesThePlannerTheTrueFuture)
{
    // The pedestrian walks right at 1 m/s, then turns up at 0.5 s.
    world::ObstacleTrack walker(7, 0.3);
    walker.addSample(-1.0, {1.0, 8.0});
    walker.addSample(0.5, {2.5, 8.0});
    walker.addSample(5.0, {2.5, 9.5});
    scenarios::Scenario scenario = emptySquare();
    scenario.world =
        world::World(world::WorkspaceBoundary::rectangle({0, 0}, {10, 10}), world::MovingObstacles({walker}));
    std::vector<Eigen::Vector2d> seen;
    auto registry = planners::PlannerRegistry::withDefaults();
    registry.add(
        "Looking",
        [&](const ompl::base::SpaceInformationPtr &si) { return std::make_shared<LookingPlanner>(si, &seen); },
        "test spy");
    EvalOptions options;
    options.oracle = true;
    const auto oracle = ClosedLoopRunner(scenario, registry, options).runTrial("Looking", 0, 1);
    const auto predicted = ClosedLoopRunner(scenario, registry, EvalOptions()).runTrial("Looking", 0, 1);
    EXPECT_EQ(oracle.outcome, Outcome::PLANNER_FAILURE);
    ASSERT_EQ(seen.size(), 2u);
    EXPECT_NEAR((seen[0] - Eigen::Vector2d(2.5, 8.0 + 0.5 * 1.5 / 4.5)).norm(), 0.0, 1e-9);  // the truth at 1 s
    EXPECT_NEAR((seen[1] - Eigen::Vector2d(3.0, 8.0)).norm(), 0.0, 1e-9);  // constant velocity from 0 s
    EXPECT_EQ(predicted.planMs.size(), 1u);
}

namespace
{
/** A planner that records the start velocity of every call and plans 1 m/s to the right in steps of 0.1 s, each
    state annotated with 1.5 m/s: a smooth trajectory's velocity that differs from its chords'. */
class HandOffPlanner : public ompl::base::Planner, public ext::SelfValidatingPlanner
{
public:
    HandOffPlanner(const ompl::base::SpaceInformationPtr &si, std::vector<Eigen::Vector2d> *starts)
        : ompl::base::Planner(si, "HandOff"), starts_(starts)
    {
    }
    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &) override
    {
        const auto *start = pdef_->getStartState(0)->as<spaces::StateTimeSpace::StateType>();
        starts_->push_back(start->velocity());
        auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
        ompl::base::ScopedState<spaces::StateTimeSpace> s(si_->getStateSpace());
        for (int k = 0; k <= 5; ++k)
        {
            s->set(start->position() + Eigen::Vector2d(0.1 * k, 0.0), {1.5, 0.0}, start->time() + 0.1 * k);
            path->append(s.get());
        }
        for (std::size_t i = 0; i + 1 < path->getStateCount(); ++i)
            if (!si_->checkMotion(path->getState(i), path->getState(i + 1)))
                return ompl::base::PlannerStatus::ABORT;
        pdef_->addSolutionPath(path, true, 1.0, getName());
        return ompl::base::PlannerStatus::APPROXIMATE_SOLUTION;
    }

private:
    std::vector<Eigen::Vector2d> *starts_;
};
}  // namespace

TEST(ClosedLoopRunner, PlannedVelocityHandsOffThePlansVelocityAtTheEndOfThePeriod)
{
    const scenarios::Scenario scenario = emptySquare();
    std::vector<Eigen::Vector2d> starts;
    auto registry = planners::PlannerRegistry::withDefaults();
    registry.add(
        "HandOff",
        [&](const ompl::base::SpaceInformationPtr &si) { return std::make_shared<HandOffPlanner>(si, &starts); },
        "test spy");
    EvalOptions options;
    options.maxTime = 0.35;
    for (const bool planned : {false, true})
    {
        starts.clear();
        options.plannedVelocity = planned;
        const auto result = ClosedLoopRunner(scenario, registry, options).runTrial("HandOff", 0, 1);
        EXPECT_EQ(result.outcome, Outcome::TIMEOUT);
        // The robot executes the chords either way: 1 m/s to the right.
        EXPECT_NEAR(result.pathLength, 0.35, 1e-9);
        ASSERT_EQ(starts.size(), 4u);
        EXPECT_TRUE(starts[0].isZero());  // at rest
        // Each period ends on a plan state: its velocity, or the executed chord's.
        const Eigen::Vector2d expected = planned ? Eigen::Vector2d(1.5, 0.0) : Eigen::Vector2d(1.0, 0.0);
        for (std::size_t k = 1; k < starts.size(); ++k)
            EXPECT_TRUE(starts[k].isApprox(expected, 1e-9)) << "call " << k << ", planned " << planned;
    }
}

// crowds_zara02's pocket (tests/resources/zara02_pocket.yaml). Four pedestrians stand round the
// robot, open only away from the goal. To a search under which waiting is free, waiting in place is always as cheap
// as anything at the horizon, so it waits until the trial times out; a cost per second (time_weight) prices the
// wait, and backing out and going round becomes the cheaper way.
TEST(ClosedLoopRunner, ATimeWeightLeavesAPocketOfStandingPedestrians)
{
    const scenarios::Scenario scenario =
        scenarios::YamlScenarioReader().read(STPLAN_TEST_RESOURCES_DIR "/zara02_pocket.yaml");
    const auto registry = planners::PlannerRegistry::withDefaults();
    for (const char *planner : {"ST-FE", "ST"})
    {
        EvalOptions options;
        options.maxTime = 12.0;  // the priced search is out within 10 s
        // No wall-clock cut: the search ends on its own, so the outcome does not depend on the machine's speed (under
        // the sanitizers a 0.1 s budget cut the priced search short and the robot stayed).
        options.timeLimit = 30.0;
        options.plannerParameters["time_weight"] = "0";  // the paper's cost
        const auto free = ClosedLoopRunner(scenario, registry, options).runTrial(planner, 0, 1);
        EXPECT_EQ(free.outcome, Outcome::TIMEOUT) << planner;
        EXPECT_LT(free.pathLength, 1.0) << planner;        // it never left
        options.plannerParameters["time_weight"] = "1.8";  // the default
        const auto priced = ClosedLoopRunner(scenario, registry, options).runTrial(planner, 0, 1);
        EXPECT_EQ(priced.outcome, Outcome::GOAL) << planner;
        EXPECT_LT(priced.timeCost, 10.0) << planner;
    }
}

TEST(ClosedLoopRunner, ATrialPlaysInTheWorldItsScenarioDrawsForIt)
{
    // The shared world is empty; the world drawn for every trial has the sudden step onto the robot's line.
    scenarios::Scenario scenario = emptySquare();
    const world::World stepped = suddenStep().world;
    std::vector<std::uint64_t> seeds;
    scenario.trialWorld = [&](std::uint64_t trialSeed)
    {
        seeds.push_back(trialSeed);
        return stepped;
    };
    const auto registry = planners::PlannerRegistry::withDefaults();
    const auto result = ClosedLoopRunner(scenario, registry, EvalOptions()).runTrial("Straight", 4, 9);
    EXPECT_EQ(result.outcome, Outcome::COLLISION);
    ASSERT_EQ(seeds.size(), 1u);
    EXPECT_EQ(seeds[0], ClosedLoopRunner::trialSeed(9, 4));
    scenario.trialWorld = nullptr;
    EXPECT_EQ(ClosedLoopRunner(scenario, registry, EvalOptions()).runTrial("Straight", 4, 9).outcome, Outcome::GOAL);
}

TEST(ClosedLoopRunner, SameSeedSameResults)
{
    const scenarios::ScenarioCatalog catalog(STPLAN_DATA_DIR);
    const scenarios::Scenario scenario = catalog.load("students003");
    const auto registry = planners::PlannerRegistry::withDefaults();
    const ClosedLoopRunner runner(scenario, registry, EvalOptions());
    for (int trial = 0; trial < 3; ++trial)
    {
        const auto a = runner.runTrial("Straight", trial, 5);
        const auto b = runner.runTrial("Straight", trial, 5);
        EXPECT_EQ(a.startTime, b.startTime);
        EXPECT_EQ(a.outcome, b.outcome);
        EXPECT_EQ(a.timeCost, b.timeCost);
        EXPECT_EQ(a.pathLength, b.pathLength);
        EXPECT_EQ(a.minClearance, b.minClearance);
        // The start is clear of every pedestrian at the start time.
        EXPECT_GE(scenario.world.groundTruth().clearance(scenario.start, a.startTime), 0.0);
    }
    EXPECT_NE(runner.drawStartTime(ClosedLoopRunner::trialSeed(5, 0)),
              runner.drawStartTime(ClosedLoopRunner::trialSeed(5, 1)));
}

TEST(ClosedLoopRunner, RejectsBadOptionsAndParameters)
{
    const scenarios::Scenario scenario = emptySquare();
    const auto registry = planners::PlannerRegistry::withDefaults();
    EvalOptions options;
    options.controlPeriod = 0.0;
    EXPECT_THROW(ClosedLoopRunner(scenario, registry, options), world::InputError);
    options = EvalOptions();
    options.plannerParameters["no_such_parameter"] = "1";
    EXPECT_THROW(ClosedLoopRunner(scenario, registry, options).runTrial("Straight", 0, 1), world::InputError);
}

TEST(EvalReport, QuantileInterpolates)
{
    EXPECT_DOUBLE_EQ(benchmarks::EvalReport::quantile({1.0, 2.0, 3.0, 4.0, 5.0}, 0.5), 3.0);
    EXPECT_DOUBLE_EQ(benchmarks::EvalReport::quantile({1.0, 2.0}, 0.95), 1.95);
    EXPECT_DOUBLE_EQ(benchmarks::EvalReport::quantile({}, 0.95), 0.0);
}
