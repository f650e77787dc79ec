#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>

#include <cmath>
#include <memory>
#include <random>

#include "common/PlannerFixtures.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/planners/reactive/DynamicChannelPlanner.h"
#include "stplan/world/Exception.h"

using namespace stplan::ext;
using namespace stplan::world;
using namespace stplan::test;
using stplan::planners::DynamicChannelPlanner;
using stplan::spaces::StateTimeSpace;
using Gate = DynamicChannelPlanner::GateSchedule;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
std::shared_ptr<StateTimeSetup> makeSetup(const MovingObstacles &obstacles)
{
    return withPlanner<DynamicChannelPlanner>(makeSquareSetup(obstacles, 10.0));
}

/** Where (y) and when the path crosses x = 5. */
bool crossing(const og::PathGeometric &path, double *y, double *t)
{
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
    {
        const auto *a = path.getState(i)->as<StateTimeSpace::StateType>();
        const auto *b = path.getState(i + 1)->as<StateTimeSpace::StateType>();
        if ((a->x() - 5.0) * (b->x() - 5.0) <= 0.0 && a->x() != b->x())
        {
            const double s = (5.0 - a->x()) / (b->x() - a->x());
            *y = a->y() + s * (b->y() - a->y());
            *t = a->time() + s * (b->time() - a->time());
            return true;
        }
    }
    return false;
}
}  // namespace

TEST(DynamicChannelPlanner, GateSwitchTimesAreTheRootsOfTheWidthQuadratic)
{
    // Two pedestrians walking at each other: |4 - 2 t| >= 1 except for t in (1.5, 2.5).
    const Gate closing = Gate::compute({4.0, 0.0}, {-2.0, 0.0}, 1.0);
    EXPECT_NEAR(closing.closedFrom, 1.5, 1e-12);
    EXPECT_NEAR(closing.closedUntil, 2.5, 1e-12);
    EXPECT_TRUE(closing.isOpen(1.5));  // exactly w_min wide is passable
    EXPECT_FALSE(closing.isOpen(2.0));
    EXPECT_DOUBLE_EQ(closing.nextOpen(2.0), 2.5);
    EXPECT_DOUBLE_EQ(closing.nextOpen(1.0), 1.0);
    // Too narrow and not moving: closed forever.
    const Gate stuck = Gate::compute({0.5, 0.0}, {0.0, 0.0}, 1.0);
    EXPECT_FALSE(stuck.isOpen(0.0));
    EXPECT_FALSE(std::isfinite(stuck.nextOpen(0.0)));
    // Opening: closed now, open from t = 1 (|1 + t| >= 2).
    const Gate opening = Gate::compute({1.0, 0.0}, {1.0, 0.0}, 2.0);
    EXPECT_FALSE(opening.isOpen(0.0));
    EXPECT_NEAR(opening.nextOpen(0.0), 1.0, 1e-12);
    // Passing side by side, never narrower than 3: always open.
    const Gate wide = Gate::compute({0.0, 3.0}, {1.0, 0.0}, 2.0);
    EXPECT_TRUE(wide.isOpen(-100.0) && wide.isOpen(0.0) && wide.isOpen(100.0));
}

TEST(DynamicChannelPlanner, GateScheduleAgreesWithTheWidthEverywhere)
{
    std::mt19937_64 engine(5);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    std::uniform_real_distribution<double> width(0.1, 3.0);
    for (int k = 0; k < 500; ++k)
    {
        const Eigen::Vector2d dp(u(engine), u(engine));
        const Eigen::Vector2d dv = k % 10 == 0 ? Eigen::Vector2d::Zero() : Eigen::Vector2d(u(engine), u(engine));
        const double w = width(engine);
        const Gate gate = Gate::compute(dp, dv, w);
        for (double t = -5.0; t <= 5.0; t += 0.01)
        {
            const double gap = (dp + dv * t).norm() - w;
            if (std::abs(gap) < 1e-7)
                continue;  // at a switch time, rounding decides
            EXPECT_EQ(gate.isOpen(t), gap >= 0.0) << "dp " << dp.transpose() << " dv " << dv.transpose() << " t " << t;
        }
    }
}

TEST(DynamicChannelPlanner, GoesStraightInAnEmptyWorld)
{
    auto setup = makeSetup(MovingObstacles());
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(everySegmentValid(*setup));
    const og::PathGeometric &path = setup->getSolutionPath();
    for (std::size_t i = 0; i < path.getStateCount(); ++i)
        EXPECT_NEAR(path.getState(i)->as<StateTimeSpace::StateType>()->y(), 5.0,
                    1e-3);  // the crossing search resolution
    const auto *end = path.getState(path.getStateCount() - 1)->as<StateTimeSpace::StateType>();
    EXPECT_NEAR(end->time(), end->x() / 1.8, 1e-6);
    EXPECT_TRUE(setup->getPlanner()->as<DynamicChannelPlanner>()->lastChannelReachesGoal());
}

TEST(DynamicChannelPlanner, ChannelAvoidsAGateTooNarrowToPass)
{
    // Two standing people 0.5 m apart on the robot's line: narrower than 2 (0.3 + 0.05) m, so the gate is closed.
    auto setup =
        makeSetup(MovingObstacles({movingDisc(1, {5.0, 4.75}, {0.0, 0.0}), movingDisc(2, {5.0, 5.25}, {0.0, 0.0})}));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(everySegmentValid(*setup));
    const auto *planner = setup->getPlanner()->as<DynamicChannelPlanner>();
    EXPECT_TRUE(planner->lastChannelReachesGoal());
    ASSERT_FALSE(planner->getLastChannel().empty());
    for (const auto &waypoint : planner->getLastChannel())
        EXPECT_FALSE(std::abs(waypoint.position.x() - 5.0) < 0.1 && std::abs(waypoint.position.y() - 5.0) < 0.25)
            << "the channel goes through the closed gate at " << waypoint.position.transpose();
    double y = 0.0;
    double t = 0.0;
    ASSERT_TRUE(crossing(setup->getSolutionPath(), &y, &t));
    EXPECT_GT(std::abs(y - 5.0), 0.55);  // around the pair, not between them
}

TEST(DynamicChannelPlanner, DoesNotCrossAGateWhileItIsClosed)
{
    // Two people walk at each other across the robot's line and meet at (5, 5) at t = 3 s: the gate between them is
    // narrower than 0.7 m for t in (2.65, 3.35) s, when the robot would cross at full speed.
    const Gate gate = Gate::compute({0.0, 6.0}, {0.0, -2.0}, 0.7);
    ASSERT_NEAR(gate.closedFrom, 2.65, 1e-9);
    ASSERT_NEAR(gate.closedUntil, 3.35, 1e-9);
    auto setup =
        makeSetup(MovingObstacles({movingDisc(1, {5.0, 2.0}, {0.0, 1.0}), movingDisc(2, {5.0, 8.0}, {0.0, -1.0})}));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(everySegmentValid(*setup));
    const og::PathGeometric &path = setup->getSolutionPath();
    EXPECT_GE(minimumClearance(*setup, path), 0.0);
    double y = 0.0;
    double t = 0.0;
    ASSERT_TRUE(crossing(path, &y, &t));
    // Between the two people (where the gate is) only while it is open.
    const double a = 2.0 + t;
    const double b = 8.0 - t;
    const bool between = y > std::min(a, b) && y < std::max(a, b);
    EXPECT_TRUE(!between || gate.isOpen(t)) << "crossed the gate at t = " << t << " while it was closed";
}

TEST(DynamicChannelPlanner, ParametersAreSetByNameAndRejectedOutOfRange)
{
    auto setup = makeSetup(MovingObstacles());
    auto planner = setup->getPlanner();
    EXPECT_TRUE(planner->params().setParam("gate_margin", "0.1"));
    EXPECT_TRUE(planner->params().setParam("max_wait", "0"));
    EXPECT_TRUE(planner->params().setParam("local_horizon", "2"));
    EXPECT_TRUE(planner->params().setParam("control_period", "0.2"));
    EXPECT_DOUBLE_EQ(planner->as<DynamicChannelPlanner>()->getGateMargin(), 0.1);
    EXPECT_DOUBLE_EQ(planner->as<DynamicChannelPlanner>()->getMaxWait(), 0.0);
    EXPECT_THROW(planner->params().setParam("max_wait", "-1"), stplan::world::Exception);
    EXPECT_THROW(planner->params().setParam("gate_margin", "2"), stplan::world::Exception);
    EXPECT_THROW(planner->params().setParam("local_horizon", "0"), stplan::world::Exception);
    EXPECT_DOUBLE_EQ(planner->as<DynamicChannelPlanner>()->getGateMargin(), 0.1);
    EXPECT_TRUE(stplan::planners::PlannerRegistry::withDefaults().contains("DC"));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    ob::PlannerData data(setup->getSpaceInformation());
    setup->getPlannerData(data);
    EXPECT_EQ(data.properties["channel_complete BOOLEAN"], "1");
}
