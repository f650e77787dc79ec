#include <gtest/gtest.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "common/PlannerFixtures.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/planners/reactive/VelocityObstaclePlanner.h"
#include "stplan/world/Exception.h"

using namespace stplan::ext;
using namespace stplan::world;
using namespace stplan::test;
using stplan::planners::VelocityObstaclePlanner;
using stplan::spaces::StateTimeSpace;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
std::shared_ptr<StateTimeSetup> makeSetup(const MovingObstacles &obstacles)
{
    return withPlanner<VelocityObstaclePlanner>(makeSquareSetup(obstacles, 10.0));
}

/** The smallest exact clearance along the solution, checking every segment on the way. */
double checkedClearance(const StateTimeSetup &setup)
{
    EXPECT_TRUE(everySegmentValid(setup));
    return minimumClearance(setup, setup.getSolutionPath());
}
}  // namespace

TEST(VelocityObstaclePlanner, TakesThePreferredVelocityWhenItIsFree)
{
    // An obstacle far off the line does not change anything.
    auto setup = makeSetup(MovingObstacles({movingDisc(1, {5.0, 9.0}, {0.5, 0.0})}));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {9.0, 5.0});
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    const og::PathGeometric &path = setup->getSolutionPath();
    const auto *end = path.getState(path.getStateCount() - 1)->as<StateTimeSpace::StateType>();
    EXPECT_LE((end->position() - Eigen::Vector2d(9.0, 5.0)).norm(), 0.3);
    EXPECT_NEAR(end->time(), end->x() / 1.8, 1e-9);  // vMax all the way
    for (std::size_t i = 0; i < path.getStateCount(); ++i)
        EXPECT_NEAR(path.getState(i)->as<StateTimeSpace::StateType>()->y(), 5.0, 1e-12);
    EXPECT_GT(checkedClearance(*setup), 0.0);
}

TEST(VelocityObstaclePlanner, SteersAroundAHeadOnObstacle)
{
    // Straight at the robot along its line to the goal: WG would be hit, VO steers around it.
    auto setup = makeSetup(MovingObstacles({movingDisc(1, {8.0, 5.0}, {-1.0, 0.0})}));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    const og::PathGeometric &path = setup->getSolutionPath();
    double deviation = 0.0;
    for (std::size_t i = 0; i < path.getStateCount(); ++i)
        deviation = std::max(deviation, std::abs(path.getState(i)->as<StateTimeSpace::StateType>()->y() - 5.0));
    EXPECT_GT(deviation, 0.3);  // it left the line by more than the safe distance
    // The prediction is exact here, so the margin of the velocity obstacles is kept all the way.
    const auto *planner = setup->getPlanner()->as<VelocityObstaclePlanner>();
    EXPECT_GE(checkedClearance(*setup), planner->getSafetyMargin() - 1e-6);
    const auto *end = path.getState(path.getStateCount() - 1)->as<StateTimeSpace::StateType>();
    EXPECT_LT(end->time(), 10.0 / 1.8 + 1.5);  // a detour, not a wait
}

TEST(VelocityObstaclePlanner, AvoidsAnObstacleCrossingFromTheSide)
{
    auto setup =
        makeSetup(MovingObstacles({movingDisc(1, {3.0, 6.7}, {0.0, -1.0}), movingDisc(2, {6.0, 2.0}, {0.0, 1.2})}));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_GE(checkedClearance(*setup), 0.05 - 1e-6);
}

TEST(VelocityObstaclePlanner, ParametersAreSetByNameAndRejectedOutOfRange)
{
    auto setup = makeSetup(MovingObstacles());
    auto planner = setup->getPlanner();
    EXPECT_TRUE(planner->params().setParam("time_horizon", "3.5"));
    EXPECT_TRUE(planner->params().setParam("safety_margin", "0.1"));
    EXPECT_TRUE(planner->params().setParam("control_period", "0.05"));
    EXPECT_DOUBLE_EQ(planner->as<VelocityObstaclePlanner>()->getTimeHorizon(), 3.5);
    EXPECT_DOUBLE_EQ(planner->as<VelocityObstaclePlanner>()->getSafetyMargin(), 0.1);
    EXPECT_THROW(planner->params().setParam("time_horizon", "0"), stplan::world::Exception);
    EXPECT_THROW(planner->params().setParam("safety_margin", "-0.1"), stplan::world::Exception);
    EXPECT_DOUBLE_EQ(planner->as<VelocityObstaclePlanner>()->getSafetyMargin(), 0.1);
    EXPECT_TRUE(stplan::planners::PlannerRegistry::withDefaults().contains("VO"));
}
