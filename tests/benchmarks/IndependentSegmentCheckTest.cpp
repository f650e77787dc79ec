// The independent segment check of stplan_path_check: its closed forms against hand-computed cases and against its
// own dense sampling, and its verdicts against the exact motion validator it is meant to be independent of.

#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>

#include <cmath>
#include <random>

#include "IndependentSegmentCheck.h"
#include "common/RandomObstacles.h"
#include "stplan/ompl_ext/StateTimeMotionValidator.h"
#include "stplan/ompl_ext/StateTimeSetup.h"

using stplan::benchmarks::IndependentSegmentCheck;
namespace ext = stplan::ext;
namespace world = stplan::world;

namespace
{
using Check = IndependentSegmentCheck;

const world::WorkspaceBoundary SQUARE = world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0});

world::MovingObstacles oneDisc(double t, const Eigen::Vector2d &position, const Eigen::Vector2d &velocity,
                               double radius)
{
    world::ObstacleTrack track(7, radius);
    track.addSample(t, position);
    track.setTailVelocity(velocity);
    return world::MovingObstacles({track});
}

/** The tracks without a jump at their first or last time: there the disc is at a position for one instant only,
    which the exact test counts and sampling at 1 ms steps almost never meets. */
world::MovingObstacles withoutEndJumps(const world::MovingObstacles &obstacles)
{
    world::MovingObstacles result;
    for (const auto &track : obstacles.tracks())
    {
        const auto &times = track.times();
        std::size_t begin = 0;
        std::size_t end = times.size();
        if (end >= 2 && times[0] == times[1])
            begin = 1;
        if (end >= 2 && times[end - 1] == times[end - 2])
            end -= 1;
        world::ObstacleTrack copy(track.id(), track.radius());
        for (std::size_t k = begin; k < end; ++k)
            copy.addSample(times[k], track.positions()[k]);
        if (track.hasTail())
            copy.setTailVelocity(track.tailVelocity());
        result.add(copy);
    }
    return result;
}

/** A random segment from a point of [0, 10]^2 at a time in [0, latestStart] s, lasting 0.01 s plus up to longest
    s, at up to speed (m/s) per axis. */
Check::Segment randomSegment(std::mt19937_64 &engine, double latestStart, double longest, double speed)
{
    std::uniform_real_distribution<double> position(0.0, 10.0);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double t0 = latestStart * unit(engine);
    const double dt = 0.01 + longest * unit(engine);
    const Eigen::Vector2d p0(position(engine), position(engine));
    const Eigen::Vector2d p1 = p0 + dt * speed * Eigen::Vector2d(2.0 * unit(engine) - 1, 2.0 * unit(engine) - 1);
    return {p0, t0, p1, t0 + dt};
}

Check checkOf(const world::MovingObstacles &discs, const world::StaticObstacles &polygons = world::StaticObstacles(),
              const world::WorkspaceBoundary &boundary = SQUARE)
{
    return Check(boundary, 1.8, discs, polygons, Check::Options());
}
}  // namespace

TEST(IndependentSegmentCheck, MinimumDistanceIsTheClampedQuadraticMinimum)
{
    double s = -1.0;
    // Passing the origin at s = 2 with a miss distance of 0.5.
    EXPECT_NEAR(Check::minimumDistance({-2.0, 0.5}, {1.0, 0.0}, 5.0, &s), 0.5, 1e-15);
    EXPECT_NEAR(s, 2.0, 1e-15);
    // The same pass cut off at s = 1: the end of the interval.
    EXPECT_NEAR(Check::minimumDistance({-2.0, 0.5}, {1.0, 0.0}, 1.0, &s), std::hypot(1.0, 0.5), 1e-15);
    EXPECT_NEAR(s, 1.0, 1e-15);
    // Moving away: the start.
    EXPECT_NEAR(Check::minimumDistance({1.0, 1.0}, {1.0, 0.0}, 3.0, &s), std::sqrt(2.0), 1e-15);
    EXPECT_EQ(s, 0.0);
    // No relative motion.
    EXPECT_NEAR(Check::minimumDistance({3.0, 4.0}, {0.0, 0.0}, 3.0, &s), 5.0, 1e-15);
}

TEST(IndependentSegmentCheck, DiscPositionFollowsSamplesJumpsAndTail)
{
    Check::Disc disc;
    disc.times = {1.0, 2.0, 2.0, 3.0};
    disc.positions = {{0.0, 0.0}, {1.0, 0.0}, {5.0, 5.0}, {5.0, 6.0}};
    Eigen::Vector2d p;
    EXPECT_FALSE(Check::discPosition(disc, 0.999, &p));
    ASSERT_TRUE(Check::discPosition(disc, 1.5, &p));
    EXPECT_NEAR((p - Eigen::Vector2d(0.5, 0.0)).norm(), 0.0, 1e-15);
    ASSERT_TRUE(Check::discPosition(disc, 2.0 - 1e-9, &p));
    EXPECT_NEAR(p.x(), 1.0, 1e-8);
    ASSERT_TRUE(Check::discPosition(disc, 2.0, &p));  // at the jump: the new position
    EXPECT_NEAR((p - Eigen::Vector2d(5.0, 5.0)).norm(), 0.0, 1e-15);
    ASSERT_TRUE(Check::discPosition(disc, 3.0, &p));
    EXPECT_NEAR((p - Eigen::Vector2d(5.0, 6.0)).norm(), 0.0, 1e-15);
    EXPECT_FALSE(Check::discPosition(disc, 3.001, &p));  // no tail: gone
    disc.hasTail = true;
    disc.tail = {0.0, -2.0};
    ASSERT_TRUE(Check::discPosition(disc, 4.0, &p));
    EXPECT_NEAR((p - Eigen::Vector2d(5.0, 4.0)).norm(), 0.0, 1e-15);
}

TEST(IndependentSegmentCheck, ExactAndDenseFindTheKnownClosestApproach)
{
    // The robot drives (1, 5) -> (2, 5) over [10, 11]; a disc of radius 0.3 crosses its path upwards, at (1.5, y)
    // with y = 4 + (t - 10), so the relative position is (s - 0.5, 1 - s), s = t - 10: closest at s = 0.75, at
    // distance sqrt(0.25^2 + 0.25^2).
    const Check check = checkOf(oneDisc(10.0, {1.5, 4.0}, {0.0, 1.0}, 0.3));
    const Check::Verdict verdict = check.check({{1.0, 5.0}, 10.0, {2.0, 5.0}, 11.0});
    const double expected = std::hypot(0.25, 0.25) - 0.3;
    EXPECT_NEAR(verdict.discExact.value, expected, 1e-12);
    EXPECT_NEAR(verdict.discExact.time, 10.75, 1e-12);
    EXPECT_EQ(verdict.discExact.where, 7);
    EXPECT_NEAR(verdict.discDense.value, expected, 1e-9);  // 10.75 is a sample time, up to rounding
    EXPECT_FALSE(verdict.any());

    const Check tight = checkOf(oneDisc(10.0, {1.5, 4.0}, {0.0, 1.0}, 0.5));
    const Check::Verdict hit = tight.check({{1.0, 5.0}, 10.0, {2.0, 5.0}, 11.0});
    EXPECT_TRUE(hit.rejected[Check::DISC_EXACT]);
    EXPECT_TRUE(hit.rejected[Check::DISC_DENSE]);
    EXPECT_FALSE(hit.rejected[Check::TIME] || hit.rejected[Check::SPEED] || hit.rejected[Check::WORKSPACE]);
}

TEST(IndependentSegmentCheck, ExactFindsAContactShorterThanTheDenseStep)
{
    // A very fast pass, closest at t = 8.0005 ms at 1e-7 m inside the disc, and inside for only about 0.5 us: the
    // samples at 8 and 9 ms are clear, the closed form finds the contact.
    const Check check = checkOf(oneDisc(0.0, {9.0005, 5.0 + 0.3 - 1e-7}, {-1000.0, 0.0}, 0.3));
    const Check::Verdict verdict = check.check({{1.0, 5.0}, 0.0, {1.0, 5.0}, 0.0105});
    EXPECT_TRUE(verdict.rejected[Check::DISC_EXACT]);
    EXPECT_NEAR(verdict.discExact.value, -1e-7, 1e-9);
    EXPECT_NEAR(verdict.discExact.time, 0.0080005, 1e-12);
    EXPECT_FALSE(verdict.rejected[Check::DISC_DENSE]);
}

TEST(IndependentSegmentCheck, RejectsBackwardTimeExcessSpeedAndLeavingTheWorkspace)
{
    const Check check = checkOf(world::MovingObstacles());
    EXPECT_TRUE(check.check({{1.0, 1.0}, 2.0, {1.5, 1.0}, 1.0}).rejected[Check::TIME]);
    EXPECT_TRUE(check.check({{1.0, 1.0}, 2.0, {1.0, 1.0}, 2.0}).rejected[Check::TIME]);
    const Check::Verdict atLimit = check.check({{1.0, 1.0}, 2.0, {2.8, 2.8}, 3.0});
    EXPECT_FALSE(atLimit.any());
    EXPECT_NEAR(atLimit.speedRatio, 1.0, 1e-12);
    EXPECT_TRUE(check.check({{1.0, 1.0}, 2.0, {2.8 + 1e-6, 1.0}, 3.0}).rejected[Check::SPEED]);
    EXPECT_TRUE(check.check({{9.5, 1.0}, 2.0, {10.0 + 1e-6, 1.0}, 3.0}).rejected[Check::WORKSPACE]);
    EXPECT_FALSE(check.check({{9.5, 1.0}, 2.0, {10.0, 1.0}, 3.0}).any());

    const Check disc =
        checkOf(world::MovingObstacles(), world::StaticObstacles(), world::WorkspaceBoundary::circle({0.0, 0.0}, 2.0));
    EXPECT_FALSE(disc.check({{0.0, 0.0}, 0.0, {2.0, 0.0}, 2.0}).any());
    EXPECT_TRUE(disc.check({{0.0, 0.0}, 0.0, {1.5, 1.5}, 2.0}).rejected[Check::WORKSPACE]);
}

TEST(IndependentSegmentCheck, PolygonsAreCheckedExactlyAndDensely)
{
    const std::vector<Eigen::Vector2d> square{{4.0, 4.0}, {6.0, 4.0}, {6.0, 6.0}, {4.0, 6.0}};
    const Check bare = checkOf(world::MovingObstacles(), world::StaticObstacles({world::StaticPolygon(square, 0.0)}));
    // Through the square.
    const Check::Verdict through = bare.check({{3.0, 5.0}, 0.0, {7.0, 5.0}, 4.0});
    EXPECT_TRUE(through.rejected[Check::POLYGON_EXACT]);
    EXPECT_TRUE(through.rejected[Check::POLYGON_DENSE]);
    EXPECT_NEAR(through.polygonExact.value, -1.0, 1e-12);  // the probe between the crossings is the centre
    // Along an edge: touching the border is clear.
    EXPECT_FALSE(bare.check({{3.0, 4.0}, 0.0, {7.0, 4.0}, 4.0}).any());
    // Past a corner 0.1 m away.
    const Check::Verdict past = bare.check({{6.1, 3.0}, 0.0, {6.1, 7.0}, 4.0});
    EXPECT_NEAR(past.polygonExact.value, 0.1, 1e-12);
    EXPECT_FALSE(past.any());
    // The same with a margin of 0.2 m: too close.
    const Check margin = checkOf(world::MovingObstacles(), world::StaticObstacles({world::StaticPolygon(square, 0.2)}));
    const Check::Verdict near = margin.check({{6.1, 3.0}, 0.0, {6.1, 7.0}, 4.0});
    EXPECT_NEAR(near.polygonExact.value, -0.1, 1e-12);
    EXPECT_TRUE(near.rejected[Check::POLYGON_EXACT]);
    EXPECT_TRUE(near.rejected[Check::POLYGON_DENSE]);
    // Wholly inside.
    EXPECT_TRUE(bare.check({{4.5, 5.0}, 0.0, {5.5, 5.0}, 1.0}).rejected[Check::POLYGON_EXACT]);
}

TEST(IndependentSegmentCheck, DenseNeverGoesBelowExactAndStaysWithinTheSamplingError)
{
    std::mt19937_64 engine(11);
    int compared = 0;
    for (int world = 0; world < 20; ++world)
    {
        const Check check = checkOf(withoutEndJumps(stplan::test::randomObstacles(engine, 20, 0.4)));
        for (int i = 0; i < 200; ++i)
        {
            const Check::Verdict v = check.check(randomSegment(engine, 5.5, 0.5, 1.8));
            if (!std::isfinite(v.discExact.value))
                continue;
            ++compared;
            // Relative speed below 2 (1.8 + 1.5) sqrt(2): between samples 1 ms apart the distance changes < 0.01 m.
            EXPECT_GE(v.discDense.value, v.discExact.value - 1e-12);
            EXPECT_LE(v.discDense.value, v.discExact.value + 0.01);
        }
    }
    EXPECT_GT(compared, 3000);
}

TEST(IndependentSegmentCheck, AgreesWithTheExactMotionValidatorAwayFromTouching)
{
    std::mt19937_64 engine(5);
    ext::StateTimeSetup setup(SQUARE, world::RobotLimits{1.8, 0.4});
    const auto si = setup.getSpaceInformation();
    ompl::base::ScopedState<stplan::spaces::StateTimeSpace> a(setup.getStateTimeSpace());
    ompl::base::ScopedState<stplan::spaces::StateTimeSpace> b(setup.getStateTimeSpace());
    int valid = 0;
    int invalid = 0;
    for (int world = 0; world < 20; ++world)
    {
        const world::MovingObstacles discs = stplan::test::randomObstacles(engine, 20, 0.4);
        setup.setObstacles(discs);
        setup.getStateTimeSpace()->setTimeBounds(0.0, 6.0);
        const Check check = checkOf(discs);
        for (int i = 0; i < 500; ++i)
        {
            // Up to 10 % over the speed limit, so that some segments break the speed rule.
            const Check::Segment segment = randomSegment(engine, 5.0, 0.9, 1.98);
            const Check::Verdict v = check.check(segment);
            if (std::abs(v.discExact.value) < 1e-6 || std::abs(v.speedRatio - 1.0) < 1e-6 ||
                std::abs(v.workspaceExcess) < 1e-6)
                continue;  // too close to a border for two implementations to agree to the last bit
            a->set(segment.p0, {0.0, 0.0}, segment.t0);
            b->set(segment.p1, {0.0, 0.0}, segment.t1);
            const bool accepted = si->checkMotion(a.get(), b.get());
            EXPECT_EQ(accepted, !v.any()) << "segment (" << segment.p0.transpose() << ", " << segment.t0 << ") -> ("
                                          << segment.p1.transpose() << ", " << segment.t1 << ")";
            (accepted ? valid : invalid) += 1;
        }
    }
    EXPECT_GT(valid, 1000);
    EXPECT_GT(invalid, 1000);
}
