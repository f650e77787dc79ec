#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <cmath>

#include "stplan/ompl_ext/ArrivalTimeObjective.h"
#include "stplan/ompl_ext/StateTimeGoalRegion.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/world/Exception.h"

using namespace stplan::ext;
using namespace stplan::world;
using stplan::spaces::StateTimeSpace;
namespace ob = ompl::base;

namespace
{
struct Fixture
{
    StateTimeSetup setup{WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}), RobotLimits{2.0, 0.3}};
    ArrivalTimeObjective objective{setup.getSpaceInformation()};
    ob::ScopedState<StateTimeSpace> a{setup.getStateTimeSpace()};
    ob::ScopedState<StateTimeSpace> b{setup.getStateTimeSpace()};
};
}  // namespace

TEST(ArrivalTimeObjective, MotionCostIsTheDurationOfAnAdmissibleMotion)
{
    Fixture f;
    f.a->set({1.0, 1.0}, {0.0, 0.0}, 2.0);
    f.b->set({3.0, 2.0}, {0.0, 0.0}, 3.5);  // 2 m in 1.5 s on x: within 2 m/s
    EXPECT_DOUBLE_EQ(f.objective.motionCost(f.a.get(), f.b.get()).value(), 1.5);
    // The heuristic is the same duration, deflated so that it stays strictly below it.
    EXPECT_NEAR(f.objective.motionCostHeuristic(f.a.get(), f.b.get()).value(), 1.5, 1e-5);
    EXPECT_LT(f.objective.motionCostHeuristic(f.a.get(), f.b.get()).value(), 1.5);
    EXPECT_DOUBLE_EQ(f.objective.motionCost(f.a.get(), f.a.get()).value(), 0.0);
    EXPECT_DOUBLE_EQ(f.objective.stateCost(f.a.get()).value(), 0.0);
    EXPECT_FALSE(f.objective.isSymmetric());
}

TEST(ArrivalTimeObjective, MotionCostIsInfiniteBackInTimeOrTooFast)
{
    Fixture f;
    f.a->set({1.0, 1.0}, {0.0, 0.0}, 2.0);
    f.b->set({3.0, 2.0}, {0.0, 0.0}, 3.5);
    EXPECT_FALSE(f.objective.isFinite(f.objective.motionCost(f.b.get(), f.a.get())));
    f.b->set({6.0, 1.0}, {0.0, 0.0}, 3.0);  // 5 m in 1 s
    EXPECT_FALSE(f.objective.isFinite(f.objective.motionCost(f.a.get(), f.b.get())));
    EXPECT_FALSE(f.objective.isFinite(f.objective.motionCostHeuristic(f.a.get(), f.b.get())));
    f.b->set({1.5, 1.0}, {0.0, 0.0}, 2.0);  // a jump in no time
    EXPECT_FALSE(f.objective.isFinite(f.objective.motionCost(f.a.get(), f.b.get())));
}

TEST(ArrivalTimeObjective, CostToGoIsTheShortestTimeToTheGoalDisc)
{
    Fixture f;
    const auto goal =
        std::make_shared<StateTimeGoalRegion>(f.setup.getSpaceInformation(), Eigen::Vector2d(9.0, 1.0), 0.5);
    f.a->set({1.0, 1.0}, {0.0, 0.0}, 0.0);  // 8 m along x: (8 - 0.5) / 2 s
    EXPECT_NEAR(f.objective.costToGo(f.a.get(), goal.get()).value(), 7.5 / 2.0, 1e-5);
    f.a->set({5.0, 5.0}, {0.0, 0.0}, 0.0);  // diagonal: |d|_inf = 4, |d|_2 = 5.657
    EXPECT_NEAR(f.objective.costToGo(f.a.get(), goal.get()).value(),
                std::max(4.0 - 0.5, (std::sqrt(32.0) - 0.5) / std::sqrt(2.0)) / 2.0, 1e-5);
    f.a->set({9.2, 1.1}, {0.0, 0.0}, 0.0);  // inside the goal disc
    EXPECT_DOUBLE_EQ(f.objective.costToGo(f.a.get(), goal.get()).value(), 0.0);
    EXPECT_TRUE(f.objective.hasCostToGoHeuristic());
}

TEST(ArrivalTimeObjective, CostToGoNeverExceedsTheTimeOfAnyStraightMotionIntoTheGoal)
{
    Fixture f;
    const auto goal =
        std::make_shared<StateTimeGoalRegion>(f.setup.getSpaceInformation(), Eigen::Vector2d(6.0, 4.0), 0.3);
    // Admissible: the fastest straight motion to any point of the goal disc takes at least the heuristic.
    for (int i = 0; i < 200; ++i)
    {
        const double angle = 0.1 * i;
        const Eigen::Vector2d p(6.0 + 5.0 * std::cos(angle), 4.0 + 3.0 * std::sin(1.3 * angle));
        f.a->set(p, {0.0, 0.0}, 0.0);
        const double h = f.objective.costToGo(f.a.get(), goal.get()).value();
        for (int k = 0; k < 16; ++k)
        {
            const double phi = k * 3.14159265358979 / 8.0;
            const Eigen::Vector2d q = Eigen::Vector2d(6.0, 4.0) + 0.3 * Eigen::Vector2d(std::cos(phi), std::sin(phi));
            EXPECT_LE(h, (q - p).cwiseAbs().maxCoeff() / 2.0 + 1e-12);
        }
    }
}

TEST(ArrivalTimeObjective, RejectsSpacesThatAreNotStateTime)
{
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    space->setBounds(0.0, 1.0);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    EXPECT_THROW(ArrivalTimeObjective objective(si), stplan::world::Exception);
}
