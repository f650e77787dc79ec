#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>

#include <cmath>
#include <random>

#include "common/PlannerFixtures.h"
#include "common/RandomObstacles.h"
#include "common/SanitizerScale.h"
#include "stplan/ompl_ext/StateTimeMotionValidator.h"
#include "stplan/ompl_ext/StateTimeSetup.h"

using namespace stplan::ext;
using namespace stplan::world;
using namespace stplan::test;
using stplan::spaces::StateTimeSpace;
namespace ob = ompl::base;

namespace
{
StateTimeSetupPtr makeSetup(const MovingObstacles &obstacles)
{
    return makeStateTimeSetup(WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}), RobotLimits{1.8, 0.5}, obstacles);
}

/** True when some 1 ms sample of the straight motion is strictly inside an obstacle's disc. */
bool sampledCollision(const MovingObstacles &obstacles, const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1,
                      double t1)
{
    const int steps = static_cast<int>(std::ceil((t1 - t0) / 1e-3));
    Eigen::Vector2d o;
    for (int k = 0; k <= steps; ++k)
    {
        const double s = static_cast<double>(k) / steps;
        const Eigen::Vector2d p = p0 + s * (p1 - p0);
        const double t = t0 + s * (t1 - t0);
        for (const auto &track : obstacles.tracks())
            if (track.positionAt(t, &o) && (p - o).norm() < track.radius())
                return true;
    }
    return false;
}

/** A random straight robot motion: ends in [0, 10]^2, starting in [0, 8] s, lasting up to 1.5 s. */
struct RandomMotion
{
    Eigen::Vector2d p0, p1;
    double t0, t1;

    explicit RandomMotion(std::mt19937_64 &engine)
    {
        std::uniform_real_distribution<double> position(0.0, 10.0);
        std::uniform_real_distribution<double> time(0.0, 8.0);
        std::uniform_real_distribution<double> duration(0.0, 1.5);
        p0 = {position(engine), position(engine)};
        p1 = {position(engine), position(engine)};
        t0 = time(engine);
        t1 = t0 + duration(engine);
    }
};
}  // namespace

TEST(StateTimeMotionValidator, NeverAcceptsWhatDenseSamplingFindsInCollision)
{
    std::mt19937_64 engine(2024);
    std::uniform_real_distribution<double> position(0.0, 10.0);
    std::uniform_real_distribution<double> speed(-1.8, 1.8);
    std::uniform_real_distribution<double> time(0.0, 5.0);
    std::uniform_real_distribution<double> duration(0.02, 0.6);

    const int total = repetitions(100000);
    int segments = 0;
    int validCount = 0;
    int invalidCount = 0;
    int acceptedButSampledCollision = 0;
    int rejectedButSampledFree = 0;
    double worstRejectedClearance = 0.0;
    while (segments < total)
    {
        // A fresh world every 1000 segments, so the test covers many obstacle layouts.
        const MovingObstacles obstacles = stplan::test::randomObstacles(engine, 16, 0.7);
        const auto holder = makeSetup(obstacles);
        StateTimeSetup &setup = *holder;
        const auto si = setup.getSpaceInformation();
        const auto validator = si->getMotionValidator();
        ob::ScopedState<StateTimeSpace> a(setup.getStateTimeSpace()), b(setup.getStateTimeSpace());
        for (int k = 0; k < 1000;)
        {
            const Eigen::Vector2d p0(position(engine), position(engine));
            const double t0 = time(engine);
            const double dt = duration(engine);
            const Eigen::Vector2d v(speed(engine), speed(engine));
            const Eigen::Vector2d p1 = p0 + v * dt;
            a->set(p0, v, t0);
            b->set(p1, v, t0 + dt);
            if (!si->isValid(a.get()) || !setup.getEnvironment()->boundary().contains(p1))
                continue;  // the validator's contract starts from a valid state inside the workspace
            ++k;
            ++segments;
            const bool exact = validator->checkMotion(a.get(), b.get());
            const bool sampled = sampledCollision(obstacles, p0, t0, p1, t0 + dt);
            exact ? ++validCount : ++invalidCount;
            if (exact && sampled)
                ++acceptedButSampledCollision;
            if (!exact && !sampled)
            {
                ++rejectedButSampledFree;
                const double clearance = obstacles.minimumClearance(p0, t0, p1, t0 + dt);
                worstRejectedClearance = std::min(worstRejectedClearance, clearance);
            }
        }
    }
    EXPECT_EQ(acceptedButSampledCollision, 0);
    // Rejections that 1 ms sampling misses are contacts shorter than one sample step (a graze, or a contact cut
    // short by a track's jump): no deeper than what the relative motion covers in 1 ms, at most
    // sqrt(2) * (1.8 + 1.5) m/s * 1 ms.
    EXPECT_GT(worstRejectedClearance, -std::sqrt(2.0) * 3.3e-3);
    EXPECT_LT(rejectedButSampledFree, segments / 100);
    // Both outcomes are well represented.
    EXPECT_GT(validCount, total / 5);
    EXPECT_GT(invalidCount, total / 20);
    RecordProperty("valid", validCount);
    RecordProperty("invalid", invalidCount);
    RecordProperty("rejected_but_sampled_free", rejectedButSampledFree);
}

TEST(StateTimeMotionValidator, RejectsBackwardTimeAndOverSpeed)
{
    const auto holder = makeSetup(MovingObstacles());
    StateTimeSetup &setup = *holder;
    const auto si = setup.getSpaceInformation();
    ob::ScopedState<StateTimeSpace> a(setup.getStateTimeSpace()), b(setup.getStateTimeSpace());
    a->set({1.0, 1.0}, {0.0, 0.0}, 1.0);
    b->set({1.0, 1.0}, {0.0, 0.0}, 1.0);
    EXPECT_FALSE(si->checkMotion(a.get(), b.get()));  // no time passes
    b->set({1.0, 1.0}, {0.0, 0.0}, 0.5);
    EXPECT_FALSE(si->checkMotion(a.get(), b.get()));  // backwards
    b->set({2.8, 1.0}, {0.0, 0.0}, 2.0);
    EXPECT_TRUE(si->checkMotion(a.get(), b.get()));  // exactly vMax on x
    b->set({2.81, 1.0}, {0.0, 0.0}, 2.0);
    EXPECT_FALSE(si->checkMotion(a.get(), b.get()));  // over vMax on x
    b->set({2.8, 2.8}, {0.0, 0.0}, 2.0);
    EXPECT_TRUE(si->checkMotion(a.get(), b.get()));  // vMax per axis, not in norm
    b->set({1.0, -0.5}, {0.0, 0.0}, 3.0);
    EXPECT_FALSE(si->checkMotion(a.get(), b.get()));  // leaves the workspace
}

TEST(StateTimeMotionValidator, LastValidIsTheFirstContact)
{
    // An obstacle at rest at (5, 5); the robot drives along y = 5 at 1 m/s from x = 1: contact at x = 4.5, t = 3.5.
    const auto holder = makeSetup(MovingObstacles({movingDisc(1, {5.0, 5.0}, {0.0, 0.0}, 0.5)}));
    StateTimeSetup &setup = *holder;
    const auto si = setup.getSpaceInformation();
    ob::ScopedState<StateTimeSpace> a(setup.getStateTimeSpace()), b(setup.getStateTimeSpace()),
        last(setup.getStateTimeSpace());
    a->set({1.0, 5.0}, {1.0, 0.0}, 0.0);
    b->set({9.0, 5.0}, {1.0, 0.0}, 8.0);
    std::pair<ob::State *, double> lastValid(last.get(), 0.0);
    EXPECT_FALSE(si->getMotionValidator()->checkMotion(a.get(), b.get(), lastValid));
    EXPECT_NEAR(lastValid.second, 3.5 / 8.0, 1e-8);
    EXPECT_NEAR(last->x(), 4.5, 1e-7);
    EXPECT_NEAR(last->time(), 3.5, 1e-7);
    EXPECT_TRUE(si->isValid(last.get()));
    EXPECT_TRUE(si->checkMotion(a.get(), last.get()));
    // A motion that stops short of the obstacle is valid through both overloads.
    b->set({4.4, 5.0}, {1.0, 0.0}, 3.4);
    EXPECT_TRUE(si->checkMotion(a.get(), b.get()));
    EXPECT_TRUE(si->getMotionValidator()->checkMotion(a.get(), b.get(), lastValid));
}

TEST(StateTimeMotionValidator, WaitingLetsACrossingObstaclePass)
{
    // An obstacle crosses y = 5 at x = 5 moving up at 1 m/s, there at t = 5.
    const auto holder = makeSetup(MovingObstacles({movingDisc(1, {5.0, 0.0}, {0.0, 1.0}, 0.5)}));
    StateTimeSetup &setup = *holder;
    const auto si = setup.getSpaceInformation();
    ob::ScopedState<StateTimeSpace> a(setup.getStateTimeSpace()), b(setup.getStateTimeSpace());
    a->set({4.0, 5.0}, {0.5, 0.0}, 4.0);
    b->set({6.0, 5.0}, {0.5, 0.0}, 8.0);
    EXPECT_FALSE(si->checkMotion(a.get(), b.get()));  // at 0.5 m/s the robot meets it
    a->set({4.0, 5.0}, {0.0, 0.0}, 6.0);
    b->set({6.0, 5.0}, {0.0, 0.0}, 7.5);
    EXPECT_TRUE(si->checkMotion(a.get(), b.get()));  // after it has passed
}

TEST(MovingObstacles, IsMotionClearIsTheSignOfTheMinimumClearance)
{
    // The validator's early-exit question against the full minimum it replaced, on random motions of both kinds.
    std::mt19937_64 engine(31);
    int clear = 0;
    int blocked = 0;
    for (int trial = 0; trial < 200; ++trial)
    {
        const MovingObstacles obstacles = stplan::test::randomObstacles(engine, 12, 0.5);
        for (int k = 0; k < 50; ++k)
        {
            const RandomMotion m(engine);
            const bool expected = obstacles.minimumClearance(m.p0, m.t0, m.p1, m.t1) >= 0.0;
            ASSERT_EQ(obstacles.isMotionClear(m.p0, m.t0, m.p1, m.t1), expected) << trial << " " << k;
            (expected ? clear : blocked) += 1;
        }
    }
    EXPECT_GT(clear, 1000);
    EXPECT_GT(blocked, 1000);
}

TEST(MovingObstacles, IsMotionClearWithAHintGivesTheSameAnswerAndNamesABlocker)
{
    // The hinted overload looks at *hint first: whatever the hint (in range or not), the answer is the plain one,
    // a clear motion leaves the hint alone, and a blocked one names an obstacle that alone blocks it. Random tracks
    // (several samples, jumps, lives) and constant-velocity predictions.
    std::mt19937_64 engine(43);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int hintsUsed = 0;
    int blocked = 0;
    for (int trial = 0; trial < 200; ++trial)
    {
        MovingObstacles obstacles;
        if (trial % 2 == 0)
            obstacles = stplan::test::randomObstacles(engine, 12, 0.5);
        for (int i = 0; trial % 2 == 1 && i < 12; ++i)
            obstacles.add(stplan::test::movingDisc(i, {10.0 * unit(engine), 10.0 * unit(engine)},
                                                   {2.0 * unit(engine) - 1.0, 2.0 * unit(engine) - 1.0}, 0.5));
        std::size_t hint = engine() % 16;  // sometimes out of range
        for (int k = 0; k < 50; ++k)
        {
            const RandomMotion m(engine);
            const std::size_t before = hint;
            const bool expected = obstacles.isMotionClear(m.p0, m.t0, m.p1, m.t1);
            ASSERT_EQ(obstacles.isMotionClear(m.p0, m.t0, m.p1, m.t1, &hint), expected) << trial << " " << k;
            if (expected)
            {
                EXPECT_EQ(hint, before);
                continue;
            }
            ++blocked;
            hintsUsed += hint == before ? 1 : 0;
            ASSERT_LT(hint, obstacles.size());
            EXPECT_FALSE(MovingObstacles({obstacles.tracks()[hint]}).isMotionClear(m.p0, m.t0, m.p1, m.t1)) << trial;
        }
    }
    EXPECT_GT(blocked, 1000);
    EXPECT_GT(hintsUsed, 100);  // the same obstacle blocks again
}

TEST(MovingObstacles, NearKeepsEveryObstacleAMotionInsideTheBoxCanEnter)
{
    // near(box, t0, t1) may drop only obstacles that never come within their radius of the box during [t0, t1]: for
    // every motion inside the box in that window, the negative part of the clearance is the same with the subset.
    std::mt19937_64 engine(37);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::size_t dropped = 0;
    std::size_t total = 0;
    int blocked = 0;
    for (int trial = 0; trial < 200; ++trial)
    {
        const MovingObstacles obstacles = stplan::test::randomObstacles(engine, 20, 0.5);
        const Eigen::Vector2d lower(8.0 * unit(engine), 8.0 * unit(engine));
        const Eigen::Vector2d upper = lower + Eigen::Vector2d(0.5 + 3.0 * unit(engine), 0.5 + 3.0 * unit(engine));
        const double t0 = 6.0 * unit(engine);
        const double t1 = t0 + 0.1 + 2.0 * unit(engine);
        const MovingObstacles near = obstacles.near(lower, upper, t0, t1);
        ASSERT_LE(near.size(), obstacles.size());
        dropped += obstacles.size() - near.size();
        total += obstacles.size();
        for (int k = 0; k < 50; ++k)
        {
            const auto inside = [&] {
                return Eigen::Vector2d(lower +
                                       (upper - lower).cwiseProduct(Eigen::Vector2d(unit(engine), unit(engine))));
            };
            const Eigen::Vector2d p0 = inside();
            const Eigen::Vector2d p1 = inside();
            const double a = t0 + (t1 - t0) * unit(engine);
            const double b = a + (t1 - a) * unit(engine);
            const double full = std::min(0.0, obstacles.minimumClearance(p0, a, p1, b));
            ASSERT_EQ(std::min(0.0, near.minimumClearance(p0, a, p1, b)), full) << trial << " " << k;
            blocked += full < 0.0 ? 1 : 0;
        }
    }
    // The test means something: obstacles were dropped, and motions were blocked by the kept ones.
    EXPECT_GT(dropped, total / 4);
    EXPECT_GT(blocked, 500);
}

TEST(MovingObstacles, IsMotionClearDecidesGrazingMotionsExactly)
{
    // The broad phase leaves every motion within 1e-9 m of a disc to the exact test: a robot passing a resting disc
    // of radius 0.5 at 0.5 m + delta from its centre is clear exactly when delta >= 0.
    for (const double delta : {1e-6, 1e-8, 2e-9, 1e-9, 5e-10, 1e-12, 0.0, -1e-12, -5e-10, -1e-9, -1e-8, -1e-6})
    {
        MovingObstacles obstacles;
        obstacles.add(stplan::test::movingDisc(0, {5.0, 5.0 + 0.5 + delta}, {0.0, 0.0}, 0.5));
        EXPECT_EQ(obstacles.isMotionClear({2.0, 5.0}, 0.0, {8.0, 5.0}, 4.0), delta >= 0.0) << delta;
        EXPECT_EQ(obstacles.isMotionClear({2.0, 5.0}, 0.0, {8.0, 5.0}, 4.0),
                  obstacles.minimumClearance({2.0, 5.0}, 0.0, {8.0, 5.0}, 4.0) >= 0.0)
            << delta;
    }
}
