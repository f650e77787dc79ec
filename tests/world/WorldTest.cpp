#include <gtest/gtest.h>

#include <cmath>

#include "stplan/world/ConstantVelocityPredictor.h"
#include "stplan/world/World.h"

using namespace stplan::world;

namespace
{
World makeWorld()
{
    ObstacleTrack walker(1, 0.4);
    walker.addSample(0.0, {0.0, 0.0});
    walker.addSample(1.0, {1.0, 0.0});
    walker.addSample(2.0, {1.0, 2.0});
    ObstacleTrack late(2, 0.4);
    late.addSample(1.5, {5.0, 5.0});
    late.addSample(3.0, {5.0, 8.0});
    MovingObstacles tracks;
    tracks.add(walker);
    tracks.add(late);
    return World(WorkspaceBoundary::rectangle({-10, -10}, {10, 10}), tracks);
}
}  // namespace

TEST(World, ObservesOnlyPresentObstaclesWithFiniteDifferenceVelocity)
{
    const World world = makeWorld();
    const Observation at1 = world.observe(1.0, 0.1);
    ASSERT_EQ(at1.obstacles.size(), 1u);
    EXPECT_EQ(at1.obstacles[0].id, 1);
    EXPECT_NEAR(at1.obstacles[0].velocity.x(), 1.0, 1e-9);
    EXPECT_NEAR(at1.obstacles[0].velocity.y(), 0.0, 1e-9);
    const Observation at15 = world.observe(1.5, 0.1);
    ASSERT_EQ(at15.obstacles.size(), 2u);
    // Obstacle 2 appears at 1.5 s: no earlier observation, so no velocity yet.
    EXPECT_EQ(at15.obstacles[1].velocity, Eigen::Vector2d::Zero());
    EXPECT_NEAR(at15.obstacles[0].velocity.y(), 2.0, 1e-9);
    EXPECT_DOUBLE_EQ(world.timeBegin(), 0.0);
    EXPECT_DOUBLE_EQ(world.timeEnd(), 3.0);
}

TEST(World, PredictionExtrapolatesTheObservation)
{
    const World world = makeWorld();
    const MovingObstacles prediction = ConstantVelocityPredictor().predict(world.observe(1.5, 0.1));
    ASSERT_EQ(prediction.size(), 2u);
    Eigen::Vector2d p;
    ASSERT_TRUE(prediction.tracks()[0].positionAt(3.5, &p));
    EXPECT_NEAR(p.x(), 1.0, 1e-9);
    EXPECT_NEAR(p.y(), 1.0 + 2.0 * 2.0, 1e-9);  // at (1, 1) at 1.5 s, moving up at 2 m/s
    EXPECT_FALSE(prediction.tracks()[0].positionAt(1.4, &p));
}

TEST(World, GroundTruthWindowMatchesTheTracks)
{
    const World world = makeWorld();
    const MovingObstacles window = world.groundTruthWindow(0.5, 2.5);
    ASSERT_EQ(window.size(), 2u);
    for (double t = 0.5; t <= 2.5; t += 0.01)
        for (std::size_t i = 0; i < 2; ++i)
        {
            Eigen::Vector2d truth, clipped;
            const bool present = world.groundTruth().tracks()[i].positionAt(t, &truth);
            ASSERT_EQ(window.tracks()[i].positionAt(t, &clipped), present) << t;
            if (present)
            {
                EXPECT_NEAR((truth - clipped).norm(), 0.0, 1e-12);
            }
        }
}

TEST(World, AnObstacleThatJumpedWithinThePeriodHasNoVelocityYet)
{
    // Leaves the square at x = 10 at 1 s and re-enters at x = 0: the difference across the jump (-99 m/s) is not
    // a velocity; the robot sees an obstacle that has just appeared.
    ObstacleTrack runner(1, 0.3);
    runner.addSample(0.0, {9.0, 5.0});
    runner.addSample(1.0, {10.0, 5.0});
    runner.addSample(1.0, {0.0, 5.0});
    runner.addSample(3.0, {2.0, 5.0});
    MovingObstacles tracks;
    tracks.add(runner);
    const World world(WorkspaceBoundary::rectangle({0, 0}, {10, 10}), tracks);
    EXPECT_NEAR(world.observe(0.95, 0.1).obstacles.at(0).velocity.x(), 1.0, 1e-9);
    EXPECT_EQ(world.observe(1.0, 0.1).obstacles.at(0).velocity, Eigen::Vector2d::Zero());
    EXPECT_EQ(world.observe(1.05, 0.1).obstacles.at(0).velocity, Eigen::Vector2d::Zero());
    EXPECT_NEAR(world.observe(1.1, 0.1).obstacles.at(0).velocity.x(), 1.0, 1e-9);
}
