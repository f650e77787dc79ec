#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>

#include <memory>

#include "common/PlannerFixtures.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/planners/reactive/WaitAndGoPlanner.h"
#include "stplan/world/Exception.h"

using namespace stplan::ext;
using namespace stplan::world;
using namespace stplan::test;
using stplan::planners::WaitAndGoPlanner;
using stplan::spaces::StateTimeSpace;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
std::shared_ptr<StateTimeSetup> makeSetup(const MovingObstacles &obstacles, double horizon = 10.0)
{
    return withPlanner<WaitAndGoPlanner>(makeSquareSetup(obstacles, horizon));
}
}  // namespace

TEST(WaitAndGoPlanner, GoesStraightAtFullSpeedInAnEmptyWorld)
{
    auto setup = makeSetup(MovingObstacles());
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 1.0, {9.0, 5.0});
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    const og::PathGeometric &path = setup->getSolutionPath();
    const auto *end = path.getState(path.getStateCount() - 1)->as<StateTimeSpace::StateType>();
    // It stops as soon as it is inside the goal region (0.3 m), having driven at vMax all the way.
    EXPECT_LE((end->position() - Eigen::Vector2d(9.0, 5.0)).norm(), 0.3);
    EXPECT_NEAR(end->time(), 1.0 + end->x() / 1.8, 1e-9);
    EXPECT_NEAR(end->y(), 5.0, 1e-9);
    EXPECT_TRUE(everySegmentValid(*setup));
}

TEST(WaitAndGoPlanner, WaitsForACrossingObstacleThenGoes)
{
    // The obstacle crosses the robot's line at x = 3 at t = 1.7 s, when the robot would be there.
    auto setup = makeSetup(MovingObstacles({movingDisc(1, {3.0, 6.7}, {0.0, -1.0})}));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(everySegmentValid(*setup));
    const og::PathGeometric &path = setup->getSolutionPath();
    bool waited = false;
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
    {
        const auto *a = path.getState(i)->as<StateTimeSpace::StateType>();
        const auto *b = path.getState(i + 1)->as<StateTimeSpace::StateType>();
        EXPECT_NEAR(b->y(), 5.0, 1e-12);  // it never steers
        if ((b->position() - a->position()).norm() < 1e-12)
        {
            waited = true;
            EXPECT_LT(a->x(), 3.0 - 0.3);  // it waits before the crossing, not in it
        }
    }
    EXPECT_TRUE(waited);
    const auto *end = path.getState(path.getStateCount() - 1)->as<StateTimeSpace::StateType>();
    EXPECT_GT(end->time(), 10.0 / 1.8 + 0.05);  // later than the straight line: it waited
}

TEST(WaitAndGoPlanner, ReturnsTheValidPrefixWhenAnObstacleRunsIntoTheWaitingRobot)
{
    // Straight down the robot's line, head-on: waiting does not help, and the waiting robot is hit.
    auto setup = makeSetup(MovingObstacles({movingDisc(1, {6.0, 5.0}, {-1.5, 0.0})}));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    EXPECT_EQ(setup->solve(1.0), ob::PlannerStatus::APPROXIMATE_SOLUTION);
    ASSERT_TRUE(setup->haveSolutionPath());
    EXPECT_TRUE(everySegmentValid(*setup));
    const og::PathGeometric &path = setup->getSolutionPath();
    const auto *end = path.getState(path.getStateCount() - 1)->as<StateTimeSpace::StateType>();
    EXPECT_LT(end->time(), 6.0 / 1.5);  // cut before the predicted contact
}

TEST(WaitAndGoPlanner, EndsAtTheHorizonWithAnApproximateSolution)
{
    auto setup = makeSetup(MovingObstacles(), 2.0);
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    EXPECT_EQ(setup->solve(1.0), ob::PlannerStatus::APPROXIMATE_SOLUTION);
    const og::PathGeometric &path = setup->getSolutionPath();
    const auto *end = path.getState(path.getStateCount() - 1)->as<StateTimeSpace::StateType>();
    EXPECT_NEAR(end->time(), 2.0, 1e-9);
    EXPECT_NEAR(end->x(), 3.6, 1e-9);
    ob::PlannerData data(setup->getSpaceInformation());
    setup->getPlannerData(data);
    EXPECT_EQ(data.numVertices(), path.getStateCount());
    EXPECT_EQ(data.numStartVertices(), 1u);
    EXPECT_EQ(data.numGoalVertices(), 0u);
}

TEST(WaitAndGoPlanner, ParametersAreSetByNameAndRejectedOutOfRange)
{
    auto setup = makeSetup(MovingObstacles());
    auto planner = setup->getPlanner();
    EXPECT_TRUE(planner->params().setParam("lookahead", "2.5"));
    EXPECT_TRUE(planner->params().setParam("control_period", "0.2"));
    EXPECT_DOUBLE_EQ(planner->as<WaitAndGoPlanner>()->getLookahead(), 2.5);
    EXPECT_DOUBLE_EQ(planner->as<WaitAndGoPlanner>()->getControlPeriod(), 0.2);
    EXPECT_THROW(planner->params().setParam("lookahead", "0"), stplan::world::Exception);
    EXPECT_THROW(planner->params().setParam("control_period", "-1"), stplan::world::Exception);
    EXPECT_DOUBLE_EQ(planner->as<WaitAndGoPlanner>()->getLookahead(), 2.5);
    EXPECT_TRUE(stplan::planners::PlannerRegistry::withDefaults().contains("WG"));
}
