// The velocity-obstacle selection of VO and of DC's channel follower (planners/src/reactive/VelocitySelection.h, a
// private header): the chosen velocity is admissible, outside every velocity obstacle when one is free, the preferred
// velocity when that is free, and the least penalised candidate when nothing is admissible.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "common/PlannerFixtures.h"
#include "reactive/VelocitySelection.h"
#include "stplan/world/DynamicEnvironment.h"
#include "stplan/world/RelativeMotion.h"

using stplan::planners::detail::VelocityObstacle;
using stplan::planners::detail::VelocitySelection;
namespace world = stplan::world;

namespace
{
const world::WorkspaceBoundary ROOM = world::WorkspaceBoundary::rectangle({-20.0, -20.0}, {20.0, 20.0});

VelocityObstacle obstacleAt(const Eigen::Vector2d &relativePosition, const Eigen::Vector2d &velocity, double radius)
{
    VelocityObstacle o;
    o.relativePosition = relativePosition;
    o.velocity = velocity;
    o.radius = radius;
    return o;
}

/** Brute force from the definition: whether the robot at velocity v comes within the obstacle's radius within the
    horizon, sampled every 0.5 ms (inflated by a hair so that grazing motions count as free). */
bool collides(const VelocityObstacle &o, const Eigen::Vector2d &v, double horizon)
{
    for (double s = 0.0; s <= horizon; s += 5e-4)
        if ((-o.relativePosition + (v - o.velocity) * s).norm() < o.radius - 1e-7)
            return true;
    return false;
}

/** Exactly (closed form) clear of every obstacle over the horizon, with a margin of 1e-6 m. */
bool clearlyFree(const std::vector<VelocityObstacle> &obstacles, const Eigen::Vector2d &v, double horizon)
{
    return std::all_of(obstacles.begin(), obstacles.end(),
                       [&](const VelocityObstacle &o) {
                           return world::relative_motion::minimumDistance(-o.relativePosition, v - o.velocity,
                                                                          horizon) > o.radius + 1e-6;
                       });
}

bool collidesWithAny(const std::vector<VelocityObstacle> &obstacles, const Eigen::Vector2d &v, double horizon)
{
    return std::any_of(obstacles.begin(), obstacles.end(),
                       [&](const VelocityObstacle &o) { return collides(o, v, horizon); });
}

double timeToCollision(const std::vector<VelocityObstacle> &obstacles, const Eigen::Vector2d &v, double horizon)
{
    double first = std::numeric_limits<double>::infinity();
    for (const auto &o : obstacles)
        first = std::min(
            first, world::relative_motion::firstTimeWithin(-o.relativePosition, v - o.velocity, horizon, o.radius));
    return first;
}

/** Random discs around the robot at the origin, none on top of it. */
std::vector<VelocityObstacle> randomCrowd(std::mt19937_64 &engine, int count)
{
    std::uniform_real_distribution<double> position(-5.0, 5.0);
    std::uniform_real_distribution<double> velocity(-1.2, 1.2);
    std::vector<VelocityObstacle> obstacles;
    while (static_cast<int>(obstacles.size()) < count)
    {
        const Eigen::Vector2d p(position(engine), position(engine));
        if (p.norm() < 0.8)
            continue;
        obstacles.push_back(obstacleAt(p, {velocity(engine), velocity(engine)}, 0.5));
    }
    return obstacles;
}
}  // namespace

TEST(VelocitySelection, InsideMatchesTheDefinitionOfTheVelocityObstacle)
{
    std::mt19937_64 engine(21);
    std::uniform_real_distribution<double> speed(-2.0, 2.0);
    const auto obstacles = randomCrowd(engine, 10);
    int disagreements = 0;
    for (int sample = 0; sample < 400; ++sample)
    {
        const Eigen::Vector2d v(speed(engine), speed(engine));
        for (const auto &o : obstacles)
        {
            const double closest = world::relative_motion::minimumDistance(-o.relativePosition, v - o.velocity, 2.0);
            if (std::abs(closest - o.radius) < 1e-3)
                continue;  // grazing: the sampled definition cannot tell
            disagreements += VelocitySelection::inside(o, v, 2.0) != collides(o, v, 2.0);
        }
    }
    EXPECT_EQ(disagreements, 0);
}

TEST(VelocitySelection, KeepsThePreferredVelocityWhenItIsFree)
{
    VelocitySelection::Options options;
    // One obstacle behind the robot, moving away.
    const std::vector<VelocityObstacle> obstacles{obstacleAt({-2.0, 0.0}, {-0.5, 0.0}, 0.5)};
    for (const Eigen::Vector2d &preferred :
         {Eigen::Vector2d(1.8, 0.0), Eigen::Vector2d(0.3, -1.1), Eigen::Vector2d(0.0, 0.0)})
    {
        bool admissible = false;
        const Eigen::Vector2d v = VelocitySelection::select(obstacles, preferred, ROOM, world::StaticObstacles(),
                                                            {0.0, 0.0}, options, &admissible);
        EXPECT_TRUE(admissible);
        EXPECT_EQ(v, preferred);
    }
    // A preferred velocity beyond the speed box is clamped to it.
    bool admissible = false;
    EXPECT_EQ(
        VelocitySelection::select({}, {3.0, -0.5}, ROOM, world::StaticObstacles(), {0.0, 0.0}, options, &admissible),
        Eigen::Vector2d(1.8, -0.5));
    EXPECT_TRUE(admissible);
}

TEST(VelocitySelection, AvoidsAHeadOnObstacleAsCloseToThePreferenceAsAFineGrid)
{
    VelocitySelection::Options options;
    const std::vector<VelocityObstacle> obstacles{obstacleAt({2.0, 0.0}, {0.0, 0.0}, 0.5)};
    const Eigen::Vector2d preferred(1.8, 0.0);
    ASSERT_TRUE(collidesWithAny(obstacles, preferred, options.timeHorizon));
    bool admissible = false;
    const Eigen::Vector2d v = VelocitySelection::select(obstacles, preferred, ROOM, world::StaticObstacles(),
                                                        {0.0, 0.0}, options, &admissible);
    ASSERT_TRUE(admissible);
    EXPECT_FALSE(collidesWithAny(obstacles, v, options.timeHorizon));
    EXPECT_LE(v.cwiseAbs().maxCoeff(), options.vMax);
    // No velocity of a 0.02 m/s grid over the speed box that is clear of the obstacle is closer to the preference.
    double closest = std::numeric_limits<double>::infinity();
    for (int i = -90; i <= 90; ++i)
        for (int j = -90; j <= 90; ++j)
        {
            const Eigen::Vector2d u(0.02 * i, 0.02 * j);
            if (clearlyFree(obstacles, u, options.timeHorizon))
                closest = std::min(closest, (u - preferred).norm());
        }
    EXPECT_LE((v - preferred).norm(), closest + 1e-5);
}

TEST(VelocitySelection, SelectedVelocityIsAdmissibleAndOutsideEveryVelocityObstacle)
{
    std::mt19937_64 engine(22);
    std::uniform_real_distribution<double> speed(-1.8, 1.8);
    std::uniform_real_distribution<double> coordinate(-3.0, 3.0);
    VelocitySelection::Options options;
    const auto room = world::WorkspaceBoundary::rectangle({-4.0, -4.0}, {4.0, 4.0});
    int admissibleCount = 0;
    for (int query = 0; query < 60; ++query)
    {
        const auto obstacles = randomCrowd(engine, 8);
        const Eigen::Vector2d p(coordinate(engine), coordinate(engine));
        const Eigen::Vector2d preferred(speed(engine), speed(engine));
        bool admissible = false;
        const Eigen::Vector2d v =
            VelocitySelection::select(obstacles, preferred, room, world::StaticObstacles(), p, options, &admissible);
        EXPECT_LE(v.cwiseAbs().maxCoeff(), options.vMax * (1.0 + 1e-12)) << query;
        EXPECT_TRUE(room.contains(p + v * options.stepDuration)) << query;  // the next control period stays inside
        if (!admissible)
            continue;
        ++admissibleCount;
        EXPECT_FALSE(collidesWithAny(obstacles, v, options.timeHorizon)) << query;
        const bool preferredIsFree = clearlyFree(obstacles, preferred, options.timeHorizon) &&
                                     room.contains(p + preferred * options.stepDuration);
        if (preferredIsFree)
        {
            EXPECT_EQ(v, preferred) << query;
        }
    }
    EXPECT_GT(admissibleCount, 40);
}

TEST(VelocitySelection, StaticPolygonsAreVelocityObstaclesToo)
{
    VelocitySelection::Options options;
    world::StaticObstacles walls;
    walls.add(world::StaticPolygon({{1.0, -1.0}, {1.5, -1.0}, {1.5, 1.0}, {1.0, 1.0}}));
    const Eigen::Vector2d preferred(1.0, 0.0);
    ASSERT_TRUE(std::isfinite(walls.firstContactFraction({0.0, 0.0}, preferred * options.timeHorizon)));
    bool admissible = false;
    const Eigen::Vector2d v = VelocitySelection::select({}, preferred, ROOM, walls, {0.0, 0.0}, options, &admissible);
    ASSERT_TRUE(admissible);
    EXPECT_FALSE(std::isfinite(walls.firstContactFraction({0.0, 0.0}, v * options.timeHorizon)));
    EXPECT_NE(v, preferred);
}

TEST(VelocitySelection, FallsBackToTheLeastPenalisedVelocityWhenNoneIsAdmissible)
{
    VelocitySelection::Options options;
    // A closing ring: 16 discs 1.5 m away, moving inwards at 1 m/s, overlapping each other.
    std::vector<VelocityObstacle> ring;
    const double pi = std::acos(-1.0);
    for (int i = 0; i < 16; ++i)
    {
        const Eigen::Vector2d direction(std::cos(2.0 * pi * i / 16), std::sin(2.0 * pi * i / 16));
        ring.push_back(obstacleAt(1.5 * direction, -1.0 * direction, 0.5));
    }
    const Eigen::Vector2d preferred(1.8, 0.0);
    bool admissible = true;
    const Eigen::Vector2d v =
        VelocitySelection::select(ring, preferred, ROOM, world::StaticObstacles(), {0.0, 0.0}, options, &admissible);
    EXPECT_FALSE(admissible);
    EXPECT_LE(v.cwiseAbs().maxCoeff(), options.vMax);
    // The penalty 1 / (time to collision) + |v - preferred| / vMax is no worse than staying or than the preference.
    const auto penalty = [&](const Eigen::Vector2d &u) {
        return 1.0 / std::max(timeToCollision(ring, u, options.timeHorizon), 1e-6) +
               (u - preferred).norm() / options.vMax;
    };
    EXPECT_LE(penalty(v), penalty(Eigen::Vector2d::Zero()));
    EXPECT_LE(penalty(v), penalty(preferred));
    EXPECT_TRUE(std::isfinite(timeToCollision(ring, v, options.timeHorizon)));
}

TEST(VelocitySelection, CollectsNearbyObstaclesWithTheirVelocityAndMargin)
{
    world::MovingObstacles obstacles;
    obstacles.add(stplan::test::movingDisc(1, {2.0, 1.0}, {-0.5, 0.25}));
    obstacles.add(stplan::test::movingDisc(2, {30.0, 0.0}, {0.0, 0.0}));  // cannot be met within the horizon
    world::ObstacleTrack gone(3, 0.3);                                    // no longer present at t = 1 s
    gone.addSample(0.0, {1.0, 1.0});
    gone.addSample(0.5, {1.0, 1.5});
    obstacles.add(gone);

    VelocitySelection::Options options;
    const auto collected = VelocitySelection::collect(obstacles, {1.0, 0.0}, 1.0, 0.1, 0.1, options);
    ASSERT_EQ(collected.size(), 1u);
    EXPECT_TRUE(collected[0].relativePosition.isApprox(Eigen::Vector2d(0.5, 1.25)));  // (1.5, 1.25) - (1, 0)
    EXPECT_EQ(collected[0].velocity, Eigen::Vector2d(-0.5, 0.25));
    EXPECT_DOUBLE_EQ(collected[0].radius, 0.4);

    // selectAvoiding is collect, then select with the control period as the step.
    const world::DynamicEnvironment environment(ROOM, obstacles);
    const Eigen::Vector2d preferred(0.5, 1.2);
    VelocitySelection::Options step = options;
    step.stepDuration = 0.1;
    bool admissible = false;
    EXPECT_EQ(
        VelocitySelection::selectAvoiding(environment, preferred, {1.0, 0.0}, 1.0, 0.1, 0.1, options),
        VelocitySelection::select(collected, preferred, ROOM, world::StaticObstacles(), {1.0, 0.0}, step, &admissible));
}
