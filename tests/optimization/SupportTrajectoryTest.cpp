#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>

#include <cmath>
#include <limits>

#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/optimization/PathMetrics.h"
#include "stplan/optimization/SupportTrajectory.h"
#include "stplan/world/Exception.h"

using stplan::optimization::SupportTrajectory;
using stplan::spaces::StateTimeSpace;
namespace ext = stplan::ext;
namespace world = stplan::world;
namespace og = ompl::geometric;

namespace
{
og::PathGeometric cornerPath(const ext::StateTimeSetup &setup)
{
    // (0, 5) at t = 1, right at 1 m/s for 1.5 s, then up at 1 m/s for 1.03 s.
    og::PathGeometric path(setup.getSpaceInformation());
    ompl::base::ScopedState<StateTimeSpace> s(setup.getStateTimeSpace());
    s->set({0.0, 5.0}, {1.0, 0.0}, 1.0);
    path.append(s.get());
    s->set({1.5, 5.0}, {0.0, 1.0}, 2.5);
    path.append(s.get());
    s->set({1.5, 6.03}, {0.0, 1.0}, 3.53);
    path.append(s.get());
    return path;
}
}  // namespace

TEST(SupportTrajectory, ResamplesAtTheTimeStepAndEndsWhereTheInputEnds)
{
    const ext::StateTimeSetup setup(world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}), {1.8, 0.3});
    const og::PathGeometric path = cornerPath(setup);
    const SupportTrajectory support = SupportTrajectory::fromPath(path, 0.1, 3);
    // 2.53 s: 24 intervals of 0.1 s and a last one of 0.13 s, then three slack states.
    ASSERT_EQ(support.size(), 26u + 3u);
    EXPECT_EQ(support.inputEndIndex(), 25u);
    EXPECT_NEAR(support.times()[24], 3.4, 1e-12);
    EXPECT_EQ(support.times()[25], 3.53);
    EXPECT_NEAR(support.times()[28], 3.83, 1e-12);
    EXPECT_TRUE(support.positions()[15].isApprox(Eigen::Vector2d(1.5, 5.0), 1e-12));
    EXPECT_TRUE(support.positions()[28].isApprox(Eigen::Vector2d(1.5, 6.03), 1e-12));  // held at the end
    EXPECT_TRUE(support.velocities()[3].isApprox(Eigen::Vector2d(1.0, 0.0), 1e-12));
    EXPECT_TRUE(support.velocities()[20].isApprox(Eigen::Vector2d(0.0, 1.0), 1e-12));
    EXPECT_TRUE(support.velocities()[27].isZero(1e-12));
}

TEST(SupportTrajectory, AtMostItsCapOfStatesAreResampled)
{
    const ext::StateTimeSetup setup(world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}), {1.8, 0.3});
    og::PathGeometric path(setup.getSpaceInformation());
    ompl::base::ScopedState<StateTimeSpace> s(setup.getStateTimeSpace());
    s->set({0.0, 5.0}, {0.0, 0.0}, 0.0);
    path.append(s.get());
    s->set({10.0, 5.0}, {0.0, 0.0}, 9999.0);
    path.append(s.get());
    // 9999 s at 0.1 s: 99991 states, within the cap.
    EXPECT_EQ(SupportTrajectory::fromPath(path, 0.1, 0).size(), 99991u);
    EXPECT_THROW(SupportTrajectory::fromPath(path, 0.1, 100), stplan::world::Exception);
    EXPECT_THROW(SupportTrajectory::fromPath(path, 0.01, 0), stplan::world::Exception);
    s->set({10.0, 5.0}, {0.0, 0.0}, std::numeric_limits<double>::infinity());
    og::PathGeometric endless(setup.getSpaceInformation());
    endless.append(path.getState(0));
    endless.append(s.get());
    EXPECT_THROW(SupportTrajectory::fromPath(endless, 0.1, 0), stplan::world::Exception);
}

TEST(SupportTrajectory, ItsPathIsTheInputMotionWhenTheCornersLieOnTheGrid)
{
    const ext::StateTimeSetup setup(world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}), {1.8, 0.3});
    const og::PathGeometric path = cornerPath(setup);
    const og::PathGeometric resampled = SupportTrajectory::fromPath(path, 0.1, 0).toPath(setup.getSpaceInformation());
    for (double t = 1.0; t <= 3.53; t += 0.01)
        EXPECT_TRUE(SupportTrajectory::positionAt(resampled, t).isApprox(SupportTrajectory::positionAt(path, t), 1e-9))
            << t;
    // Each waypoint carries the velocity of the motion that leaves it.
    const auto *s = resampled.getState(4)->as<StateTimeSpace::StateType>();
    EXPECT_TRUE(s->velocity().isApprox(Eigen::Vector2d(1.0, 0.0), 1e-12));
    EXPECT_TRUE(std::isinf(stplan::optimization::firstInvalidTime(resampled)));
}

TEST(SupportTrajectory, ItsPathCarriesTheSupportVelocitiesWithinTheBounds)
{
    // What the back end optimized, not the chords: the closed loop's planned_velocity hand-off reads it.
    const ext::StateTimeSetup setup(world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}), {1.8, 0.3});
    SupportTrajectory support = SupportTrajectory::fromPath(cornerPath(setup), 0.1, 0);
    support.velocities()[7] = Eigen::Vector2d(0.8, 0.3);
    support.velocities()[8] = Eigen::Vector2d(2.5, -2.0);
    const og::PathGeometric path = support.toPath(setup.getSpaceInformation());
    ASSERT_EQ(path.getStateCount(), support.size());
    EXPECT_TRUE(path.getState(7)->as<StateTimeSpace::StateType>()->velocity().isApprox(Eigen::Vector2d(0.8, 0.3)));
    EXPECT_TRUE(path.getState(8)->as<StateTimeSpace::StateType>()->velocity().isApprox(Eigen::Vector2d(1.8, -1.8)));
    EXPECT_TRUE(std::isinf(stplan::optimization::firstInvalidTime(path)));
}

TEST(SupportTrajectory, AnnotatedVelocityInterpolatesTheStatesVelocitiesAndHoldsThemBeyondTheEnds)
{
    // What a warm start begins from: the velocities the path's states carry, not its chords'.
    const ext::StateTimeSetup setup(world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}), {1.8, 0.3});
    const og::PathGeometric path = cornerPath(setup);  // annotated (1, 0), (0, 1), (0, 1)
    EXPECT_TRUE(SupportTrajectory::annotatedVelocityAt(path, 0.5).isApprox(Eigen::Vector2d(1.0, 0.0)));
    EXPECT_TRUE(SupportTrajectory::annotatedVelocityAt(path, 1.75).isApprox(Eigen::Vector2d(0.5, 0.5)));
    EXPECT_TRUE(SupportTrajectory::annotatedVelocityAt(path, 3.0).isApprox(Eigen::Vector2d(0.0, 1.0)));
    EXPECT_TRUE(SupportTrajectory::annotatedVelocityAt(path, 9.0).isApprox(Eigen::Vector2d(0.0, 1.0)));
    // Positions interpolate the waypoints, in the same way.
    EXPECT_TRUE(SupportTrajectory::positionAt(path, 1.75).isApprox(Eigen::Vector2d(0.75, 5.0)));
}

TEST(PathMetrics, MeanSquaredAccelerationCountsTheCornerAndTheStart)
{
    const ext::StateTimeSetup setup(world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}), {1.8, 0.3});
    const og::PathGeometric path = cornerPath(setup);
    // Starting at the path's own velocity: one corner, |(0, 1) - (1, 0)|^2 / 0.1^2 = 200, over 26 steps.
    EXPECT_NEAR(stplan::optimization::meanSquaredAcceleration(path, {1.0, 0.0}, 0.1), 200.0 / 26.0, 1e-9);
    // Starting at rest adds |(1, 0)|^2 / 0.01 = 100.
    EXPECT_NEAR(stplan::optimization::meanSquaredAcceleration(path, {0.0, 0.0}, 0.1), 300.0 / 26.0, 1e-9);
    // Up to t = 2.0 the path is straight.
    EXPECT_NEAR(stplan::optimization::meanSquaredAcceleration(path, {1.0, 0.0}, 0.1, 2.0), 0.0, 1e-9);
}
