#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stplan/world/Exception.h"
#include "stplan/world/ObstacleTrack.h"

using stplan::world::LinearMotion;
using stplan::world::ObstacleTrack;

TEST(ObstacleTrack, InterpolatesLinearlyBetweenSamples)
{
    ObstacleTrack track(3, 0.4);
    track.addSample(1.0, {0.0, 0.0});
    track.addSample(2.0, {2.0, 4.0});
    Eigen::Vector2d p;
    ASSERT_TRUE(track.positionAt(1.25, &p));
    EXPECT_DOUBLE_EQ(p.x(), 0.5);
    EXPECT_DOUBLE_EQ(p.y(), 1.0);
    ASSERT_TRUE(track.positionAt(2.0, &p));
    EXPECT_DOUBLE_EQ(p.x(), 2.0);
}

TEST(ObstacleTrack, IsAbsentOutsideItsLife)
{
    ObstacleTrack track(3, 0.4);
    track.addSample(1.0, {0.0, 0.0});
    track.addSample(2.0, {2.0, 4.0});
    Eigen::Vector2d p;
    EXPECT_FALSE(track.positionAt(0.999, &p));
    EXPECT_FALSE(track.positionAt(2.001, &p));
    EXPECT_TRUE(track.isPresent(1.0));
    EXPECT_FALSE(track.isPresent(2.5));
}

TEST(ObstacleTrack, TailExtrapolatesForever)
{
    ObstacleTrack track(1, 0.3);
    track.addSample(5.0, {1.0, 1.0});
    track.setTailVelocity({1.0, -0.5});
    Eigen::Vector2d p;
    ASSERT_TRUE(track.positionAt(105.0, &p));
    EXPECT_DOUBLE_EQ(p.x(), 101.0);
    EXPECT_DOUBLE_EQ(p.y(), -49.0);
    EXPECT_TRUE(std::isinf(track.endTime()));
    EXPECT_FALSE(track.positionAt(4.0, &p));
}

TEST(ObstacleTrack, EqualTimesAreAJump)
{
    ObstacleTrack track(1, 0.3);
    track.addSample(0.0, {9.0, 5.0});
    track.addSample(1.0, {10.0, 5.0});
    track.addSample(1.0, {0.0, 5.0});
    track.addSample(2.0, {1.0, 5.0});
    Eigen::Vector2d p;
    ASSERT_TRUE(track.positionAt(0.999, &p));
    EXPECT_NEAR(p.x(), 9.999, 1e-12);
    ASSERT_TRUE(track.positionAt(1.0, &p));
    EXPECT_DOUBLE_EQ(p.x(), 0.0);  // after the jump
    std::vector<LinearMotion> pieces;
    track.forEachMotion(0.5, 1.5, [&](const LinearMotion &m) { pieces.push_back(m); });
    ASSERT_EQ(pieces.size(), 2u);
    EXPECT_DOUBLE_EQ(pieces[0].timeBegin, 0.5);
    EXPECT_DOUBLE_EQ(pieces[0].position.x(), 9.5);
    EXPECT_DOUBLE_EQ(pieces[0].timeEnd, 1.0);
    EXPECT_DOUBLE_EQ(pieces[1].timeBegin, 1.0);
    EXPECT_DOUBLE_EQ(pieces[1].position.x(), 0.0);
    EXPECT_DOUBLE_EQ(pieces[1].timeEnd, 1.5);
    EXPECT_DOUBLE_EQ(pieces[1].at(1.5).x(), 0.5);
}

TEST(ObstacleTrack, ForEachMotionClipsToTheWindow)
{
    ObstacleTrack track(1, 0.3);
    for (int k = 0; k <= 10; ++k)
        track.addSample(0.1 * k, {static_cast<double>(k * k), 0.0});
    std::vector<LinearMotion> pieces;
    track.forEachMotion(0.25, 0.45, [&](const LinearMotion &m) { pieces.push_back(m); });
    ASSERT_EQ(pieces.size(), 3u);
    EXPECT_DOUBLE_EQ(pieces.front().timeBegin, 0.25);
    EXPECT_NEAR(pieces.front().position.x(), 6.5, 1e-12);  // between 4 (t=0.2) and 9 (t=0.3)
    EXPECT_DOUBLE_EQ(pieces.back().timeEnd, 0.45);
    EXPECT_NEAR(pieces.back().at(0.45).x(), 20.5, 1e-12);  // between 16 and 25
    pieces.clear();
    track.forEachMotion(2.0, 3.0, [&](const LinearMotion &m) { pieces.push_back(m); });
    EXPECT_TRUE(pieces.empty());
}

TEST(ObstacleTrack, SingleSampleIsAnInstant)
{
    ObstacleTrack track(1, 0.3);
    track.addSample(2.0, {1.0, 1.0});
    std::vector<LinearMotion> pieces;
    track.forEachMotion(1.0, 3.0, [&](const LinearMotion &m) { pieces.push_back(m); });
    ASSERT_EQ(pieces.size(), 1u);
    EXPECT_DOUBLE_EQ(pieces[0].timeBegin, 2.0);
    EXPECT_DOUBLE_EQ(pieces[0].timeEnd, 2.0);
}

TEST(ObstacleTrack, RejectsBadSamples)
{
    ObstacleTrack track(1, 0.3);
    track.addSample(1.0, {0.0, 0.0});
    EXPECT_THROW(track.addSample(0.5, {0.0, 0.0}), stplan::world::Exception);
    EXPECT_THROW(track.addSample(2.0, {std::nan(""), 0.0}), stplan::world::Exception);
    EXPECT_THROW(track.setTailVelocity({INFINITY, 0.0}), stplan::world::Exception);
    EXPECT_THROW(ObstacleTrack(2, 0.0), stplan::world::Exception);
    EXPECT_THROW(ObstacleTrack(2, -1.0), stplan::world::Exception);
}

/** A step whose difference of positions or velocity overflows is refused: kept, it would make every later use of
    the track NaN. */
TEST(ObstacleTrack, RejectsStepsWhoseMotionOverflows)
{
    ObstacleTrack wide(1, 0.3);
    wide.addSample(0.0, {0.0, 1e308});
    EXPECT_THROW(wide.addSample(1.0, {0.0, -1e308}), stplan::world::Exception);
    ObstacleTrack fast(2, 0.3);
    fast.addSample(0.0, {0.0, 0.0});
    EXPECT_THROW(fast.addSample(1e-310, {1.0, 0.0}), stplan::world::Exception);
    fast.addSample(0.0, {1e300, 0.0});  // a jump has no velocity
    fast.addSample(1.0, {1e300, 1.0});
    EXPECT_EQ(fast.sampleCount(), 3u);
}

TEST(ObstacleTrack, JumpsWithinFindsJumpsInAHalfOpenWindow)
{
    ObstacleTrack track(1, 0.3);
    track.addSample(0.0, {0.0, 0.0});
    track.addSample(1.0, {1.0, 0.0});
    track.addSample(1.0, {9.0, 0.0});  // re-enters elsewhere at 1 s
    track.addSample(2.0, {8.0, 0.0});
    track.addSample(2.0, {8.0, 0.0});  // a repeated sample, not a jump
    track.addSample(3.0, {7.0, 0.0});
    EXPECT_TRUE(track.jumpsWithin(0.9, 1.0));
    EXPECT_TRUE(track.jumpsWithin(0.5, 1.5));
    EXPECT_FALSE(track.jumpsWithin(1.0, 1.1));  // the window is (begin, end]
    EXPECT_FALSE(track.jumpsWithin(0.0, 0.99));
    EXPECT_FALSE(track.jumpsWithin(1.5, 3.0));
}
