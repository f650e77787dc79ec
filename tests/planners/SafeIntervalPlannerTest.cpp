#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "common/PlannerFixtures.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/planners/frontend/StateTimeAStar.h"
#include "stplan/planners/reference/SafeIntervalPlanner.h"
#include "stplan/planners/reference/SafeIntervals.h"
#include "stplan/planners/reference/StraightLinePlanner.h"
#include "stplan/scenarios/YamlScenarioReader.h"
#include "stplan/world/Exception.h"

using namespace stplan::ext;
using namespace stplan::world;
using namespace stplan::test;
using stplan::planners::SafeIntervalPlanner;
using stplan::planners::safeIntervals;
using stplan::planners::TimeInterval;
using stplan::scenarios::Scenario;
using stplan::scenarios::YamlScenarioReader;
using stplan::spaces::StateTimeSpace;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
const std::string RESOURCES = STPLAN_TEST_RESOURCES_DIR;
constexpr double INF = std::numeric_limits<double>::infinity();

const StateTimeSpace::StateType *stateAt(const og::PathGeometric &path, std::size_t i)
{
    return path.getState(i)->as<StateTimeSpace::StateType>();
}

/** The longest time the path stands still at one position, s. */
double longestWait(const og::PathGeometric &path)
{
    double longest = 0.0;
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
        if (stateAt(path, i)->position() == stateAt(path, i + 1)->position())
            longest = std::max(longest, stateAt(path, i + 1)->time() - stateAt(path, i)->time());
    return longest;
}

std::shared_ptr<StateTimeSetup> sippSetup(const Scenario &scenario, double horizon = 10.0)
{
    auto setup = withPlanner<SafeIntervalPlanner>(
        makeStateTimeSetup(scenario.world.boundary(), scenario.limits, scenario.world.groundTruth(), horizon));
    setup->getPlanner()->params().setParam("horizon", std::to_string(horizon));
    return setup;
}
}  // namespace

TEST(SafeIntervals, ADiscCrossingAPointLeavesTheTimesBeforeAndAfterIt)
{
    // A disc of 0.5 m at (-5, 0) moving at 1 m/s along x covers the origin for |t - 5| < 0.5.
    const MovingObstacles crossing({movingDisc(0, {-5.0, 0.0}, {1.0, 0.0}, 0.5)});
    auto intervals = safeIntervals(crossing, {0.0, 0.0}, 0.0, 20.0);
    ASSERT_EQ(intervals.size(), 2u);
    EXPECT_DOUBLE_EQ(intervals[0].begin, 0.0);
    EXPECT_NEAR(intervals[0].end, 4.5, 1e-12);
    EXPECT_NEAR(intervals[1].begin, 5.5, 1e-12);
    EXPECT_EQ(intervals[1].end, INF);
    // At 0.3 m off its line: covered for |t - 5| < 0.4.
    intervals = safeIntervals(crossing, {0.0, 0.3}, 0.0, 20.0);
    ASSERT_EQ(intervals.size(), 2u);
    EXPECT_NEAR(intervals[0].end, 4.6, 1e-12);
    EXPECT_NEAR(intervals[1].begin, 5.4, 1e-12);
    // Exactly 0.5 m off its line it only touches: safe throughout. A window that ends before it comes is safe too.
    EXPECT_EQ(safeIntervals(crossing, {0.0, 0.5}, 0.0, 20.0).size(), 1u);
    intervals = safeIntervals(crossing, {0.0, 0.0}, 0.0, 4.0);
    ASSERT_EQ(intervals.size(), 1u);
    EXPECT_EQ(intervals[0].end, INF);

    // A disc standing on the point for ever leaves nothing; one that leaves at t = 2 (the end of its track) leaves
    // [2, inf).
    EXPECT_TRUE(safeIntervals(MovingObstacles({movingDisc(0, {0.0, 0.0}, {0.0, 0.0})}), {0.0, 0.0}, 0.0, 10.0).empty());
    ObstacleTrack leaving(1, 0.5);
    leaving.addSample(0.0, {0.1, 0.0});
    leaving.addSample(2.0, {0.1, 0.0});
    intervals = safeIntervals(MovingObstacles({leaving}), {0.0, 0.0}, 0.0, 10.0);
    ASSERT_EQ(intervals.size(), 1u);
    EXPECT_DOUBLE_EQ(intervals[0].begin, 2.0);
    // Two discs whose covered times overlap make one unsafe stretch.
    const MovingObstacles two(
        {movingDisc(0, {-5.0, 0.0}, {1.0, 0.0}, 0.5), movingDisc(1, {0.0, -5.2}, {0.0, 1.0}, 0.5)});
    intervals = safeIntervals(two, {0.0, 0.0}, 0.0, 20.0);
    ASSERT_EQ(intervals.size(), 2u);
    EXPECT_NEAR(intervals[0].end, 4.5, 1e-12);
    EXPECT_NEAR(intervals[1].begin, 5.7, 1e-12);
}

TEST(SafeIntervalPlanner, WaitsForTheDoorAndArrivesAtTheOptimalTime)
{
    const Scenario scenario = YamlScenarioReader().read(RESOURCES + "/sipp_door.yaml");
    const auto setup = sippSetup(scenario);
    setup->setQuery(scenario.start, {0.0, 0.0}, 0.0, scenario.goal);

    // The straight line runs into the disc.
    auto straight = std::make_shared<stplan::planners::StraightLinePlanner>(setup->getSpaceInformation());
    straight->setProblemDefinition(setup->getProblemDefinition());
    EXPECT_EQ(straight->solve(ob::timedPlannerTerminationCondition(1.0)), ob::PlannerStatus::ABORT);

    ASSERT_EQ(setup->solve(ob::timedPlannerTerminationCondition(10.0)), ob::PlannerStatus::EXACT_SOLUTION);
    const og::PathGeometric &path = setup->getSolutionPath();
    EXPECT_TRUE(everySegmentValid(*setup, path));
    EXPECT_NEAR((stateAt(path, path.getStateCount() - 1)->position() - scenario.goal).norm(), 0.0, 1e-9);
    // The closed-form earliest arrival (sipp_door.yaml), to the departure bisection's 1e-4 s.
    const double optimum = 3.0 + (4.0 + std::sqrt(0.45 * 0.45 - 0.1 * 0.1)) / 1.8;
    EXPECT_GE(arrivalOf(path), optimum - 1e-9);
    EXPECT_LE(arrivalOf(path), optimum + 2e-4);
    // It got there by waiting in front of the door, not by pacing: straight at full speed it would reach the door
    // at 2.2 s.
    EXPECT_GT(longestWait(path), 0.5);
}

TEST(SafeIntervalPlanner, CrossesTheMovingGapInAWall)
{
    const Scenario scenario = YamlScenarioReader().read(RESOURCES + "/moving_gap.yaml");
    const auto setup = sippSetup(scenario);
    setup->setQuery(scenario.start, {0.0, 0.0}, 0.0, scenario.goal);
    ASSERT_EQ(setup->solve(ob::timedPlannerTerminationCondition(10.0)), ob::PlannerStatus::EXACT_SOLUTION);
    const og::PathGeometric &path = setup->getSolutionPath();
    EXPECT_TRUE(everySegmentValid(*setup, path));
    // No planner crosses x = 5 before the free-space time 5 / 1.8 s, and the earliest arrival is not later than
    // ST-FE's on the same query.
    const double stFe = [&]
    {
        const auto other = withPlanner<stplan::planners::StateTimeAStar>(
            makeStateTimeSetup(scenario.world.boundary(), scenario.limits, scenario.world.groundTruth(), 10.0));
        other->getPlanner()->params().setParam("horizon", "10");
        other->setQuery(scenario.start, {0.0, 0.0}, 0.0, scenario.goal);
        EXPECT_EQ(other->solve(ob::timedPlannerTerminationCondition(10.0)), ob::PlannerStatus::EXACT_SOLUTION);
        return arrivalOf(other->getSolutionPath());
    }();
    EXPECT_GE(arrivalOf(path), 10.0 / 1.8);
    EXPECT_LE(arrivalOf(path), stFe + 1e-9);
}

TEST(SafeIntervalPlanner, FreeSpaceArrivalIsTheShortestTimeOnTheLattice)
{
    const auto setup = withPlanner<SafeIntervalPlanner>(makeSquareSetup(MovingObstacles(), 10.0));
    setup->getPlanner()->params().setParam("horizon", "10");
    // On the lattice: the per-axis limit makes the Chebyshev distance over vMax the shortest time, and diagonals
    // reach it.
    setup->setQuery({1.0, 2.0}, {0.0, 0.0}, 0.0, {8.0, 5.0});
    ASSERT_EQ(setup->solve(ob::timedPlannerTerminationCondition(5.0)), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(everySegmentValid(*setup));
    EXPECT_NEAR(arrivalOf(setup->getSolutionPath()), 7.0 / 1.8, 1e-9);
    // Off the lattice, within one lattice move of it.
    setup->setQuery({1.03, 2.07}, {0.0, 0.0}, 0.0, {8.0, 5.0});
    ASSERT_EQ(setup->solve(ob::timedPlannerTerminationCondition(5.0)), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(everySegmentValid(*setup));
    EXPECT_GE(arrivalOf(setup->getSolutionPath()), 6.97 / 1.8 - 1e-9);
    EXPECT_LE(arrivalOf(setup->getSolutionPath()), 6.97 / 1.8 + 0.1 / 1.8 + 1e-9);

    // The planner data is the search tree: a start vertex and one edge per node after it.
    ob::PlannerData data(setup->getSpaceInformation());
    setup->getPlanner()->getPlannerData(data);
    const auto *sipp = setup->getPlanner()->as<SafeIntervalPlanner>();
    EXPECT_EQ(data.numVertices(), sipp->getNodeCount());
    EXPECT_EQ(data.numEdges(), sipp->getNodeCount() - 1);
    EXPECT_EQ(data.numStartVertices(), 1u);
    EXPECT_EQ(data.numGoalVertices(), 1u);
}

TEST(SafeIntervalPlanner, GoalHeldForEverGivesAValidPartialPath)
{
    // A disc stands on the goal for ever: the search reaches the horizon and returns the path that got furthest.
    const auto setup = withPlanner<SafeIntervalPlanner>(
        makeSquareSetup(MovingObstacles({movingDisc(0, {8.0, 5.0}, {0.0, 0.0}, 0.5)}), 6.0));
    // horizon = 0 (the default): the search reaches the end of the setup's 6 s time window.
    EXPECT_DOUBLE_EQ(setup->getPlanner()->as<SafeIntervalPlanner>()->getHorizon(), 0.0);
    setup->setQuery({1.0, 5.0}, {0.5, 0.0}, 0.0, {8.0, 5.0});
    ASSERT_EQ(setup->solve(ob::timedPlannerTerminationCondition(5.0)), ob::PlannerStatus::APPROXIMATE_SOLUTION);
    const og::PathGeometric &path = setup->getSolutionPath();
    EXPECT_TRUE(everySegmentValid(*setup, path));
    EXPECT_EQ(stateAt(path, 0)->velocity(), Eigen::Vector2d(0.5, 0.0));  // the start keeps the robot's own state
    EXPECT_LT((stateAt(path, path.getStateCount() - 1)->position() - Eigen::Vector2d(8.0, 5.0)).norm(), 1.0);

    // With goal_reach = disc, a lattice point within the goal threshold is enough, but not one inside the disc:
    // still partial here (the disc is wider than the threshold).
    EXPECT_TRUE(setup->getPlanner()->params().setParam("goal_reach", "disc"));
    setup->getProblemDefinition()->clearSolutionPaths();
    EXPECT_EQ(setup->solve(ob::timedPlannerTerminationCondition(5.0)), ob::PlannerStatus::APPROXIMATE_SOLUTION);
}

TEST(SafeIntervalPlanner, GoalDiscReachesTheThresholdEarlier)
{
    const auto setup = withPlanner<SafeIntervalPlanner>(makeSquareSetup(MovingObstacles(), 10.0));
    auto &params = setup->getPlanner()->params();
    params.setParam("horizon", "10");
    setup->setQuery({1.0, 5.0}, {0.0, 0.0}, 0.0, {8.0, 5.0});
    const double threshold = setup->getProblemDefinition()->getGoal()->as<StateTimeGoalRegion>()->getThreshold();
    ASSERT_GT(threshold, 0.1);
    ASSERT_EQ(setup->solve(ob::timedPlannerTerminationCondition(5.0)), ob::PlannerStatus::EXACT_SOLUTION);
    const double toPoint = arrivalOf(setup->getSolutionPath());
    EXPECT_TRUE(params.setParam("goal_reach", "disc"));
    setup->getProblemDefinition()->clearSolutionPaths();
    ASSERT_EQ(setup->solve(ob::timedPlannerTerminationCondition(5.0)), ob::PlannerStatus::EXACT_SOLUTION);
    const og::PathGeometric &path = setup->getSolutionPath();
    EXPECT_LE((stateAt(path, path.getStateCount() - 1)->position() - Eigen::Vector2d(8.0, 5.0)).norm(),
              threshold + 1e-9);
    EXPECT_LT(arrivalOf(path), toPoint - 0.05);
}

namespace
{
/** A 1 m lattice in the 10 m square with a parked 0.1 m disc halfway between the start (0, 5) and its neighbour
    (1, 5): the moves across it are blocked at every departure, the points themselves are safe for ever. SIPP's
    longest horizon and finest departure step would try 3.6e6 departures per blocked move. */
std::shared_ptr<StateTimeSetup> blockedMovesSetup()
{
    const auto setup =
        withPlanner<SafeIntervalPlanner>(makeSquareSetup(MovingObstacles({movingDisc(0, {0.5, 5.0}, {0.0, 0.0}, 0.1)})));
    auto &params = setup->getPlanner()->params();
    EXPECT_TRUE(params.setParam("resolution", "1"));
    EXPECT_TRUE(params.setParam("horizon", "3600"));
    EXPECT_TRUE(params.setParam("departure_step", "0.001"));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {9.0, 5.0});
    return setup;
}
}  // namespace

TEST(SafeIntervalPlanner, DeparturesPerBlockedMoveAreCappedByWideningTheStep)
{
    const auto setup = blockedMovesSetup();
    ASSERT_EQ(setup->solve(ob::plannerNonTerminatingCondition()), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(everySegmentValid(*setup, setup->getSolutionPath()));
    // At most 10001 departures for each of the few blocked moves out of the points near the disc.
    const std::size_t checked = setup->getPlanner()->as<SafeIntervalPlanner>()->getCheckedMotionCount();
    EXPECT_GT(checked, 10000u);
    EXPECT_LT(checked, 400000u);
}

TEST(SafeIntervalPlanner, TheTerminationConditionStopsTheDeparturesOfOneMove)
{
    const auto setup = blockedMovesSetup();
    auto checks = std::make_shared<int>(0);
    const ob::PlannerTerminationCondition afterThreeChecks([checks] { return ++*checks > 3; });
    const auto status = setup->solve(afterThreeChecks);
    EXPECT_NE(status, ob::PlannerStatus::EXACT_SOLUTION);
    // The first expansion's blocked move stops at the fourth look, after 4 x 64 departures (not 10001).
    const std::size_t checked = setup->getPlanner()->as<SafeIntervalPlanner>()->getCheckedMotionCount();
    EXPECT_GE(checked, 3u * 64u);
    EXPECT_LE(checked, 4u * 64u + 64u);
}

TEST(SafeIntervalPlanner, ParametersAreSetByNameAndCheckedAndTheRegistryKnowsIt)
{
    const auto setup = withPlanner<SafeIntervalPlanner>(makeSquareSetup(MovingObstacles()));
    auto &params = setup->getPlanner()->params();
    const auto *sipp = setup->getPlanner()->as<SafeIntervalPlanner>();
    EXPECT_TRUE(params.setParam("resolution", "0.05"));
    EXPECT_DOUBLE_EQ(sipp->getResolution(), 0.05);
    EXPECT_TRUE(params.setParam("connectivity", "16"));
    EXPECT_EQ(sipp->getConnectivity(), 16);
    EXPECT_THROW(params.setParam("connectivity", "6"), stplan::world::Exception);
    EXPECT_THROW(params.setParam("resolution", "0"), stplan::world::Exception);
    EXPECT_THROW(params.setParam("departure_step", "2"), stplan::world::Exception);
    EXPECT_THROW(params.setParam("goal_reach", "near"), stplan::world::Exception);
    EXPECT_THROW(params.setParam("heuristic_weight", "0.5"), stplan::world::Exception);
    EXPECT_EQ(sipp->getConnectivity(), 16);

    const auto registry = stplan::planners::PlannerRegistry::withDefaults();
    EXPECT_EQ(registry.create("SIPP", setup->getSpaceInformation())->getName(), "SIPP");
    EXPECT_TRUE(registry.contains("SIPP+TESDF"));
}
