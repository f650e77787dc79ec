#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/InputErrors.h"
#include "stplan/scenarios/SimulationGenerator.h"
#include "stplan/world/Exception.h"

using stplan::scenarios::Scenario;
using stplan::scenarios::SimulationGenerator;
using stplan::world::InputError;
using stplan::world::ObstacleTrack;
using stplan::world::WorkspaceBoundary;

namespace
{
Scenario generate(const SimulationGenerator::Options &options = SimulationGenerator::Options())
{
    return SimulationGenerator(options).generate();
}

/** Calls f(t0, p0, t1, p1) for every piece of the track that is not a jump. */
template <class F>
void forEachPiece(const ObstacleTrack &track, F &&f)
{
    const auto &t = track.times();
    const auto &p = track.positions();
    for (std::size_t i = 0; i + 1 < t.size(); ++i)
        if (t[i + 1] > t[i])
            f(t[i], p[i], t[i + 1], p[i + 1]);
}

std::string messageOf(const SimulationGenerator::Options &options)
{
    return stplan::test::inputErrorOf([&] { SimulationGenerator{options}; });
}
}  // namespace

TEST(SimulationGenerator, DefaultsAreThePapers)
{
    const Scenario s = generate();
    EXPECT_EQ(s.name, "sim");
    EXPECT_EQ(s.description, "simulation 10x10 m, 40 obstacles at 1.2-1.8 m/s, seed 1, an obstacle process per trial");
    EXPECT_EQ(s.world.groundTruth().size(), 40u);
    EXPECT_EQ(s.world.boundary().shape(), WorkspaceBoundary::Shape::RECTANGLE);
    EXPECT_DOUBLE_EQ(s.world.boundary().lowerCorner().x(), 0.0);
    EXPECT_DOUBLE_EQ(s.world.boundary().lowerCorner().y(), 0.0);
    EXPECT_DOUBLE_EQ(s.world.boundary().upperCorner().x(), 10.0);
    EXPECT_DOUBLE_EQ(s.world.boundary().upperCorner().y(), 10.0);
    EXPECT_EQ(s.start, Eigen::Vector2d(0.0, 5.0));
    EXPECT_EQ(s.goal, Eigen::Vector2d(10.0, 5.0));
    EXPECT_DOUBLE_EQ(s.limits.vMax, 1.8);
    EXPECT_DOUBLE_EQ(s.limits.safeDistance, 0.3);
    EXPECT_DOUBLE_EQ(s.trialTimeBegin, 0.0);
    EXPECT_DOUBLE_EQ(s.trialTimeEnd, 560.0);
    EXPECT_DOUBLE_EQ(s.world.timeBegin(), 0.0);
    EXPECT_DOUBLE_EQ(s.world.timeEnd(), 600.0);
    std::set<int> ids;
    for (const ObstacleTrack &track : s.world.groundTruth().tracks())
    {
        ids.insert(track.id());
        EXPECT_DOUBLE_EQ(track.radius(), 0.3);
        EXPECT_DOUBLE_EQ(track.beginTime(), 0.0);
        EXPECT_DOUBLE_EQ(track.endTime(), 600.0);
        EXPECT_FALSE(track.hasTail());
    }
    EXPECT_EQ(ids.size(), 40u);
}

TEST(SimulationGenerator, FirstDrawsArePortable)
{
    // The first obstacle's start position is the first two 53-bit doubles of mt19937_64 seeded with 1, times 10:
    // fixed by the standard's definition of the engine, on every platform.
    std::mt19937_64 engine(1);
    const double x = SimulationGenerator::uniform01(engine);
    const double y = SimulationGenerator::uniform01(engine);
    EXPECT_EQ(x, static_cast<double>(UINT64_C(2469588189546311528) >> 11) * 0x1.0p-53);
    EXPECT_EQ(y, static_cast<double>(UINT64_C(2516265689700432462) >> 11) * 0x1.0p-53);
    const Scenario s = generate();
    EXPECT_EQ(s.world.groundTruth().tracks()[0].positions()[0], Eigen::Vector2d(10.0 * x, 10.0 * y));
}

TEST(SimulationGenerator, ReproducibleForASeedAndDifferentForAnother)
{
    SimulationGenerator::Options options;
    options.seed = 7;
    const Scenario a = generate(options);
    const Scenario b = generate(options);
    options.seed = 8;
    const Scenario c = generate(options);
    ASSERT_EQ(a.world.groundTruth().size(), b.world.groundTruth().size());
    for (std::size_t i = 0; i < a.world.groundTruth().size(); ++i)
    {
        const ObstacleTrack &ta = a.world.groundTruth().tracks()[i];
        const ObstacleTrack &tb = b.world.groundTruth().tracks()[i];
        EXPECT_EQ(ta.times(), tb.times());
        EXPECT_EQ(ta.positions(), tb.positions());
    }
    int differing = 0;
    for (std::size_t i = 0; i < a.world.groundTruth().size(); ++i)
        differing +=
            a.world.groundTruth().tracks()[i].positions()[0] != c.world.groundTruth().tracks()[i].positions()[0];
    EXPECT_EQ(differing, 40);
    EXPECT_EQ(c.description, "simulation 10x10 m, 40 obstacles at 1.2-1.8 m/s, seed 8, an obstacle process per trial");
}

TEST(SimulationGenerator, ObstacleCounts)
{
    for (int n : {0, 1, 10, 60})
    {
        SimulationGenerator::Options options;
        options.obstacles = n;
        EXPECT_EQ(generate(options).world.groundTruth().size(), static_cast<std::size_t>(n));
    }
}

TEST(SimulationGenerator, SpeedsWithinRangeAndConstantPerObstacle)
{
    SimulationGenerator::Options options;
    options.obstacles = 200;
    options.speedMin = 0.5;
    options.speedMax = 2.5;
    options.seed = 3;
    const Scenario s = generate(options);
    double lowest = std::numeric_limits<double>::infinity();
    double highest = 0.0;
    for (const ObstacleTrack &track : s.world.groundTruth().tracks())
    {
        std::vector<Eigen::Vector2d> velocities;
        forEachPiece(track, [&](double t0, const Eigen::Vector2d &p0, double t1, const Eigen::Vector2d &p1)
                     { velocities.push_back((p1 - p0) / (t1 - t0)); });
        ASSERT_FALSE(velocities.empty());
        const double speed = velocities.front().norm();
        EXPECT_GE(speed, 0.5 - 1e-9);
        EXPECT_LE(speed, 2.5 + 1e-9);
        lowest = std::min(lowest, speed);
        highest = std::max(highest, speed);
        for (const Eigen::Vector2d &v : velocities)  // the same velocity on every piece, across re-entries too
            EXPECT_LT((v - velocities.front()).norm(), 1e-6) << "obstacle " << track.id();
    }
    // 200 uniform draws cover most of the range.
    EXPECT_LT(lowest, 0.6);
    EXPECT_GT(highest, 2.4);
}

TEST(SimulationGenerator, ObstaclesNeverLeaveTheSquare)
{
    SimulationGenerator::Options options;
    options.obstacles = 60;
    options.size = 8.0;
    options.seed = 11;
    const Scenario s = generate(options);
    for (const ObstacleTrack &track : s.world.groundTruth().tracks())
    {
        for (const Eigen::Vector2d &p : track.positions())
        {
            EXPECT_GE(p.minCoeff(), 0.0);
            EXPECT_LE(p.maxCoeff(), 8.0);
        }
        for (int k = 0; k <= 12000; ++k)
        {
            const double t = 0.05 * k;
            Eigen::Vector2d p;
            ASSERT_TRUE(track.positionAt(t, &p)) << "obstacle " << track.id() << " absent at " << t;
            ASSERT_GE(p.minCoeff(), -1e-9) << "obstacle " << track.id() << " at " << t;
            ASSERT_LE(p.maxCoeff(), 8.0 + 1e-9) << "obstacle " << track.id() << " at " << t;
        }
    }
}

TEST(SimulationGenerator, ReentersAtTheAntipodalPoint)
{
    SimulationGenerator::Options options;
    options.seed = 5;
    const Scenario s = generate(options);
    const Eigen::Vector2d centre(5.0, 5.0);
    std::size_t jumps = 0;
    for (const ObstacleTrack &track : s.world.groundTruth().tracks())
    {
        const auto &t = track.times();
        const auto &p = track.positions();
        std::vector<Eigen::Vector2d> exits;
        for (std::size_t i = 0; i + 1 < t.size(); ++i)
        {
            if (t[i + 1] != t[i])
                continue;
            ++jumps;
            const Eigen::Vector2d &q = p[i];
            // The exit point is on the border, the re-entry point its reflection through the centre.
            const double toBorder = std::min(q.minCoeff(), 10.0 - q.maxCoeff());
            EXPECT_NEAR(toBorder, 0.0, 1e-12);
            EXPECT_LT((p[i + 1] - (centre - (q - centre))).norm(), 1e-12);
            exits.push_back(q);
            // Exits happen only while moving outwards, and the sample before was inside at an earlier time.
            ASSERT_GT(i, 0u);
            EXPECT_LT(t[i - 1], t[i]);
        }
        // The antipodal rule makes the motion periodic over two chords: two distinct exit points at most.
        std::vector<Eigen::Vector2d> distinct;
        for (const Eigen::Vector2d &q : exits)
            if (std::none_of(distinct.begin(), distinct.end(),
                             [&](const Eigen::Vector2d &d) { return (d - q).norm() < 1e-9; }))
                distinct.push_back(q);
        EXPECT_LE(distinct.size(), 2u) << "obstacle " << track.id();
    }
    // 40 obstacles at >= 1.2 m/s for 600 s in a 10 m square re-enter many times.
    EXPECT_GT(jumps, 40u * 20u);
}

TEST(SimulationGenerator, PositionsAndHeadingsLookUniform)
{
    SimulationGenerator::Options options;
    options.obstacles = 4000;
    options.duration = 60.0;
    options.seed = 2;
    const Scenario s = generate(options);
    Eigen::Vector2d meanPosition(0.0, 0.0);
    Eigen::Vector2d meanDirection(0.0, 0.0);
    int quadrant[4] = {0, 0, 0, 0};
    for (const ObstacleTrack &track : s.world.groundTruth().tracks())
    {
        const Eigen::Vector2d p0 = track.positions()[0];
        const Eigen::Vector2d v = (track.positions()[1] - p0) / (track.times()[1] - track.times()[0]);
        meanPosition += p0;
        meanDirection += v.normalized();
        ++quadrant[(v.x() > 0 ? 1 : 0) + (v.y() > 0 ? 2 : 0)];
    }
    meanPosition /= 4000.0;
    meanDirection /= 4000.0;
    EXPECT_NEAR(meanPosition.x(), 5.0, 0.2);
    EXPECT_NEAR(meanPosition.y(), 5.0, 0.2);
    EXPECT_LT(meanDirection.norm(), 0.05);
    for (int q : quadrant)
        EXPECT_NEAR(q, 1000, 120);
}

TEST(SimulationGenerator, ParametersReachTheScenario)
{
    SimulationGenerator::Options options;
    options.obstacles = 5;
    options.size = 20.0;
    options.duration = 100.0;
    options.safeDistance = 0.5;
    options.vMax = 2.2;
    options.speedMin = 1.0;
    options.speedMax = 1.0;
    options.seed = 42;
    const Scenario s = generate(options);
    EXPECT_EQ(s.description, "simulation 20x20 m, 5 obstacles at 1-1 m/s, seed 42, an obstacle process per trial");
    EXPECT_EQ(s.start, Eigen::Vector2d(0.0, 10.0));
    EXPECT_EQ(s.goal, Eigen::Vector2d(20.0, 10.0));
    EXPECT_DOUBLE_EQ(s.limits.vMax, 2.2);
    EXPECT_DOUBLE_EQ(s.limits.safeDistance, 0.5);
    EXPECT_DOUBLE_EQ(s.trialTimeEnd, 60.0);
    EXPECT_DOUBLE_EQ(s.world.timeEnd(), 100.0);
    for (const ObstacleTrack &track : s.world.groundTruth().tracks())
    {
        EXPECT_DOUBLE_EQ(track.radius(), 0.5);
        forEachPiece(track, [&](double t0, const Eigen::Vector2d &p0, double t1, const Eigen::Vector2d &p1)
                     { EXPECT_NEAR((p1 - p0).norm() / (t1 - t0), 1.0, 1e-9); });
    }
}

TEST(SimulationGenerator, StaticObstaclesStayPut)
{
    SimulationGenerator::Options options;
    options.speedMin = 0.0;
    options.speedMax = 0.0;
    const Scenario s = generate(options);
    for (const ObstacleTrack &track : s.world.groundTruth().tracks())
    {
        ASSERT_EQ(track.sampleCount(), 2u);
        EXPECT_EQ(track.positions()[0], track.positions()[1]);
    }
}

TEST(SimulationGenerator, ExitTime)
{
    EXPECT_DOUBLE_EQ(SimulationGenerator::exitTime({5.0, 5.0}, {1.0, 0.0}, 10.0), 5.0);
    EXPECT_DOUBLE_EQ(SimulationGenerator::exitTime({5.0, 5.0}, {-2.0, 1.0}, 10.0), 2.5);
    EXPECT_DOUBLE_EQ(SimulationGenerator::exitTime({1.0, 9.0}, {0.5, 2.0}, 10.0), 0.5);
    EXPECT_DOUBLE_EQ(SimulationGenerator::exitTime({0.0, 3.0}, {-1.0, 0.0}, 10.0), 0.0);
    EXPECT_DOUBLE_EQ(SimulationGenerator::exitTime({2.0, 2.0}, {1.0, 1.0}, 4.0), 2.0);  // through the corner
    EXPECT_EQ(SimulationGenerator::exitTime({2.0, 2.0}, {0.0, 0.0}, 4.0), std::numeric_limits<double>::infinity());
}

TEST(SimulationGenerator, RejectsBadOptionsNamingTheKey)
{
    const std::vector<std::pair<std::string, void (*)(SimulationGenerator::Options &)>> cases = {
        {"obstacles: must be a whole number >= 0", [](SimulationGenerator::Options &o) { o.obstacles = -1; }},
        {"obstacles:", [](SimulationGenerator::Options &o) { o.obstacles = 1000000; }},
        {"speed_min:", [](SimulationGenerator::Options &o) { o.speedMin = -0.1; }},
        {"speed_min:", [](SimulationGenerator::Options &o) { o.speedMin = std::nan(""); }},
        {"speed_max:", [](SimulationGenerator::Options &o) { o.speedMax = 1.0; }},
        {"speed_max:", [](SimulationGenerator::Options &o) { o.speedMax = HUGE_VAL; }},
        {"size:", [](SimulationGenerator::Options &o) { o.size = 0.0; }},
        {"size:", [](SimulationGenerator::Options &o) { o.size = 0.5; }},
        {"duration:", [](SimulationGenerator::Options &o) { o.duration = 59.0; }},
        {"duration:", [](SimulationGenerator::Options &o) { o.duration = 1e9; }},
        {"safe_distance:", [](SimulationGenerator::Options &o) { o.safeDistance = 0.0; }},
        {"v_max:", [](SimulationGenerator::Options &o) { o.vMax = -1.8; }},
        // The ranges of InputLimits.
        {"speed_max: must be at most 10000", [](SimulationGenerator::Options &o) { o.speedMax = 1e5; }},
        {"size: must be at most 1e+06", [](SimulationGenerator::Options &o) { o.size = 1e7; }},
        {"safe_distance: must be between", [](SimulationGenerator::Options &o) { o.safeDistance = 1e-300; }},
        {"v_max: must be between", [](SimulationGenerator::Options &o) { o.vMax = 1e-300; }},
        {"v_max: must be between", [](SimulationGenerator::Options &o) { o.vMax = 1e5; }},
    };
    for (const auto &[expected, change] : cases)
    {
        SimulationGenerator::Options options;
        change(options);
        const std::string message = messageOf(options);
        EXPECT_EQ(message.rfind(expected, 0), 0u) << "expected '" << expected << "...', got '" << message << "'";
    }
    SimulationGenerator::Options minimal;
    minimal.obstacles = 0;
    minimal.duration = 60.0;
    EXPECT_NO_THROW(SimulationGenerator{minimal});

    // Options that are each fine but together would need billions of samples fail before allocating them.
    SimulationGenerator::Options huge;
    huge.obstacles = 1;
    huge.size = 1.0;
    huge.speedMax = 1e4;
    huge.duration = 86400.0;
    try
    {
        SimulationGenerator(huge).generate();
        ADD_FAILURE() << "no error";
    }
    catch (const InputError &e)
    {
        EXPECT_EQ(std::string(e.what()).rfind("speed_max: the obstacles would re-enter the square too often", 0), 0u)
            << e.what();
    }
}

TEST(SimulationGenerator, EveryTrialDrawsItsOwnProcessUnlessShared)
{
    SimulationGenerator::Options options;
    options.seed = 3;
    const Scenario perTrial = generate(options);
    ASSERT_TRUE(perTrial.trialWorld);
    // The world of trial seed s is the simulation generated with seed s.
    SimulationGenerator::Options seeded = options;
    seeded.seed = 77;
    const auto expected = generate(seeded).world.groundTruth().tracks();
    const auto drawn = perTrial.worldForTrial(77).groundTruth().tracks();
    ASSERT_EQ(drawn.size(), expected.size());
    for (std::size_t i = 0; i < drawn.size(); ++i)
    {
        EXPECT_EQ(drawn[i].times(), expected[i].times());
        EXPECT_EQ(drawn[i].positions(), expected[i].positions());
    }
    EXPECT_NE(perTrial.worldForTrial(78).groundTruth().tracks()[0].positions()[0], drawn[0].positions()[0]);

    options.worldPerTrial = false;
    const Scenario shared = generate(options);
    EXPECT_FALSE(shared.trialWorld);
    EXPECT_EQ(shared.worldForTrial(77).groundTruth().tracks()[0].positions(),
              perTrial.world.groundTruth().tracks()[0].positions());
    EXPECT_EQ(shared.description,
              "simulation 10x10 m, 40 obstacles at 1.2-1.8 m/s, seed 3, one obstacle process for all trials");
}
