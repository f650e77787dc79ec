// The motion checks' broad phase (world/include/stplan/world/MovingObstacleGrid.h): the same answers as the
// plain scan of MovingObstacles, whatever the obstacles, the motion and the hint.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "common/PlannerFixtures.h"
#include "common/RandomObstacles.h"
#include "stplan/world/MovingObstacleGrid.h"

using stplan::world::MovingObstacleGrid;
using stplan::world::MovingObstacles;
using stplan::world::ObstacleTrack;

namespace
{
/** Constant-velocity discs that appear at times in [0, 2] s, some far away or fast, with a few other tracks. */
MovingObstacles crowd(std::mt19937_64 &engine, int count, double size)
{
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    MovingObstacles obstacles = stplan::test::randomObstacles(engine, count / 4, 0.4);  // half of them not linear
    for (int i = count / 4; i < count; ++i)
    {
        ObstacleTrack track(i, 0.2 + 0.4 * unit(engine));
        const double far = unit(engine) < 0.05 ? 1e3 : 1.0;
        track.addSample(2.0 * unit(engine) * (unit(engine) < 0.3 ? 1.0 : 0.0),
                        {far * size * unit(engine), size * unit(engine)});
        const double speed = unit(engine) < 0.1 ? 20.0 : 2.0;
        track.setTailVelocity({speed * (unit(engine) - 0.5), speed * (unit(engine) - 0.5)});
        obstacles.add(track);
    }
    return obstacles;
}
}  // namespace

TEST(MovingObstacleGrid, GivesThePlainScansAnswerOnRandomMotions)
{
    std::mt19937_64 engine(71);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int clear = 0;
    int blocked = 0;
    int outsideTheBuckets = 0;
    for (int scene = 0; scene < 60; ++scene)
    {
        const double size = scene % 3 == 0 ? 35.0 : 10.0;
        const MovingObstacles obstacles = crowd(engine, scene % 3 == 0 ? 400 : 40, size);
        const MovingObstacleGrid grid(obstacles);
        ASSERT_TRUE(grid.indexed());
        std::size_t gridHint = engine() % 50;
        std::size_t scanHint = gridHint;
        for (int k = 0; k < 300; ++k)
        {
            // Short motions like a planner's, and now and then a long one, one out of the buckets' time or reversed.
            const Eigen::Vector2d p0(size * unit(engine), size * unit(engine));
            const double reach = k % 10 == 0 ? size : 2.0;
            const Eigen::Vector2d p1 = p0 + reach * Eigen::Vector2d(unit(engine) - 0.5, unit(engine) - 0.5);
            const double t0 = k % 25 == 0 ? -1.0 + 10.0 * unit(engine) : 6.0 * unit(engine);
            const double t1 = k % 50 == 1 ? t0 - 0.1 : t0 + (k % 10 == 0 ? 4.0 : 1.2) * unit(engine);
            const bool expected = obstacles.isMotionClear(p0, t0, p1, t1);
            ASSERT_EQ(grid.isMotionClear(obstacles, p0, t0, p1, t1, &gridHint), expected)
                << "scene " << scene << " motion " << k;
            ASSERT_EQ(obstacles.isMotionClear(p0, t0, p1, t1, &scanHint), expected);
            if (!expected)
            {
                // The hint names an obstacle that alone blocks the motion.
                ASSERT_LT(gridHint, obstacles.size());
                EXPECT_FALSE(obstacles.isMotionClearOf(gridHint, p0, t0, p1, t1));
            }
            (expected ? clear : blocked) += 1;
            outsideTheBuckets += t0 < 0.0 || t1 >= MovingObstacleGrid::BUCKET_SECONDS * MovingObstacleGrid::BUCKETS;
        }
    }
    EXPECT_GT(clear, 4000);
    EXPECT_GT(blocked, 4000);
    EXPECT_GT(outsideTheBuckets, 100);
}

TEST(MovingObstacleGrid, AMotionGrazingADiscAtItsRadiusIsDecidedAsByTheScan)
{
    // The robot passes a disc at exactly its radius, and just inside and outside it: the boxes' padding must keep
    // the disc among the candidates, so that the exact test decides.
    for (const double delta : {-1e-9, 0.0, 1e-9, 1e-6})
    {
        MovingObstacles obstacles({stplan::test::movingDisc(0, {5.0, 5.5 + delta}, {0.0, 0.0}, 0.5),
                                   stplan::test::movingDisc(1, {0.0, 0.0}, {1.0, 0.0}, 0.3)});
        const MovingObstacleGrid grid(obstacles);
        std::size_t hint = 1;
        EXPECT_EQ(grid.isMotionClear(obstacles, {2.0, 5.0}, 0.2, {8.0, 5.0}, 4.2, &hint),
                  obstacles.isMotionClear({2.0, 5.0}, 0.2, {8.0, 5.0}, 4.2))
            << delta;
    }
}

TEST(MovingObstacleGrid, WithoutConstantVelocityTracksEveryQueryIsThePlainScan)
{
    std::mt19937_64 engine(73);
    const MovingObstacles random = stplan::test::randomObstacles(engine, 20, 0.4);
    MovingObstacles obstacles;
    for (const auto &track : random.tracks())
        if (track.sampleCount() > 1)
            obstacles.add(track);
    const MovingObstacleGrid grid(obstacles);
    EXPECT_FALSE(grid.indexed());
    std::size_t hint = 0;
    EXPECT_EQ(grid.isMotionClear(obstacles, {1.0, 1.0}, 0.0, {9.0, 9.0}, 3.0, &hint),
              obstacles.isMotionClear({1.0, 1.0}, 0.0, {9.0, 9.0}, 3.0));
    const MovingObstacleGrid empty{MovingObstacles()};
    EXPECT_TRUE(empty.isMotionClear(MovingObstacles(), {1.0, 1.0}, 0.0, {9.0, 9.0}, 3.0, &hint));
}

TEST(MovingObstacleGrid, PastItsEntryCapItIndexesNothingAndGivesTheIndexedAnswers)
{
    std::mt19937_64 engine(79);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const MovingObstacles obstacles = crowd(engine, 40, 10.0);
    const MovingObstacleGrid indexedGrid(obstacles);
    const MovingObstacleGrid cappedGrid(obstacles, 10);
    ASSERT_TRUE(indexedGrid.indexed());
    EXPECT_FALSE(cappedGrid.indexed());
    int blocked = 0;
    for (int k = 0; k < 2000; ++k)
    {
        const Eigen::Vector2d p0(10.0 * unit(engine), 10.0 * unit(engine));
        const Eigen::Vector2d p1 = p0 + 2.0 * Eigen::Vector2d(unit(engine) - 0.5, unit(engine) - 0.5);
        const double t0 = 6.0 * unit(engine);
        const double t1 = t0 + 1.2 * unit(engine);
        std::size_t indexedHint = obstacles.size();
        std::size_t cappedHint = obstacles.size();
        const bool expected = indexedGrid.isMotionClear(obstacles, p0, t0, p1, t1, &indexedHint);
        ASSERT_EQ(cappedGrid.isMotionClear(obstacles, p0, t0, p1, t1, &cappedHint), expected) << k;
        ASSERT_EQ(obstacles.isMotionClear(p0, t0, p1, t1), expected) << k;
        if (!expected)
        {
            ASSERT_LT(cappedHint, obstacles.size());
            EXPECT_FALSE(obstacles.isMotionClearOf(cappedHint, p0, t0, p1, t1));
            ++blocked;
        }
    }
    EXPECT_GT(blocked, 100);
}

TEST(MovingObstacleGrid, ManyLargeDiscsCloseTogetherAreLeftToThePlainScan)
{
    // 400 discs of radius 300 m within 1 m of each other: each meets nearly all 128 x 128 cells of every bucket, 7.7e7
    // entries in all, over MAX_ENTRIES.
    std::mt19937_64 engine(83);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    MovingObstacles obstacles;
    for (int i = 0; i < 400; ++i)
        obstacles.add(stplan::test::movingDisc(i, {unit(engine), unit(engine)}, {0.1, 0.0}, 300.0));
    const MovingObstacleGrid grid(obstacles);
    EXPECT_FALSE(grid.indexed());
    std::size_t hint = obstacles.size();
    EXPECT_FALSE(grid.isMotionClear(obstacles, {0.0, 0.0}, 0.0, {1.0, 0.0}, 1.0, &hint));
    EXPECT_LT(hint, obstacles.size());
    EXPECT_TRUE(grid.isMotionClear(obstacles, {2000.0, 0.0}, 0.0, {2001.0, 0.0}, 1.0, &hint));
    EXPECT_EQ(grid.isMotionClear(obstacles, {350.0, 0.0}, 1.0, {250.0, 0.0}, 4.0, &hint),
              obstacles.isMotionClear({350.0, 0.0}, 1.0, {250.0, 0.0}, 4.0));
}
