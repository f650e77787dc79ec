#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "common/InputErrors.h"
#include "common/PlannerFixtures.h"
#include "common/RandomObstacles.h"
#include "stplan/optimization/AnalyticTimedEsdf.h"
#include "stplan/optimization/GridTimedEsdf.h"
#include "stplan/world/Exception.h"

using namespace stplan::optimization;
using stplan::test::exceptionOf;
namespace world = stplan::world;

namespace
{
world::StaticObstacles onePillar()
{
    world::StaticObstacles pillars;
    pillars.add(world::StaticPolygon({{4.0, 4.0}, {5.0, 4.0}, {5.0, 5.0}, {4.0, 5.0}}, 0.1));
    return pillars;
}
}  // namespace

TEST(AnalyticTimedEsdf, DistanceIsTheClearanceOfTheObstacles)
{
    std::mt19937_64 engine(1);
    std::uniform_real_distribution<double> position(0.0, 10.0);
    std::uniform_real_distribution<double> time(0.0, 6.0);
    const world::MovingObstacles obstacles = stplan::test::randomObstacles(engine, 12, 0.4);
    const world::StaticObstacles pillars = onePillar();
    AnalyticTimedEsdf field(obstacles, pillars);
    field.setSlices({0.0, 0.1, 0.2}, {0.1, 0.1, 0.0});
    for (int trial = 0; trial < 1000; ++trial)
    {
        const Eigen::Vector2d p(position(engine), position(engine));
        const double t = trial % 3 == 0 ? 0.1 * (trial % 9 / 3) : time(engine);  // cached slices and other times
        const double expected = std::min(obstacles.clearance(p, t), pillars.clearance(p));
        Eigen::Vector2d gradient;
        EXPECT_NEAR(field.distance(p, t, &gradient), expected, 1e-12) << trial;
        EXPECT_NEAR(gradient.norm(), 1.0, 1e-9);
    }
}

TEST(AnalyticTimedEsdf, SynchronizedSweptDistanceIsTheMotionValidatorsClearance)
{
    std::mt19937_64 engine(2);
    std::uniform_real_distribution<double> position(0.0, 10.0);
    std::uniform_real_distribution<double> velocity(-1.8, 1.8);
    std::uniform_real_distribution<double> time(0.0, 5.0);
    const world::MovingObstacles obstacles = stplan::test::randomObstacles(engine, 12, 0.4);
    AnalyticTimedEsdf::Options synchronized;
    synchronized.sweptQuery = AnalyticTimedEsdf::SweptQuery::SYNCHRONIZED;
    const AnalyticTimedEsdf exact(obstacles, world::StaticObstacles(), synchronized);
    const AnalyticTimedEsdf segment(obstacles, world::StaticObstacles());
    for (int trial = 0; trial < 1000; ++trial)
    {
        const Eigen::Vector2d p(position(engine), position(engine));
        const Eigen::Vector2d v(velocity(engine), velocity(engine));
        const double t = time(engine);
        const double d = 0.1 + 0.4 * (trial % 5) / 4.0;
        const double reference = obstacles.minimumClearance(p, t, p + v * d, t + d);
        const double value = exact.sweptDistance(p, v, t, d, nullptr, nullptr);
        EXPECT_NEAR(value, reference, 1e-9) << trial;
        // The paper's segment-against-segment distance is never larger: it is the conservative one.
        EXPECT_LE(segment.sweptDistance(p, v, t, d, nullptr, nullptr), value + 1e-12) << trial;
    }
}

TEST(AnalyticTimedEsdf, SweptDistanceToAPolygonIsTheSegmentDistance)
{
    const AnalyticTimedEsdf field(world::MovingObstacles(), onePillar());
    Eigen::Vector2d gp;
    Eigen::Vector2d gv;
    // Passing under the pillar at y = 3.5, 0.5 below it: 0.4 clear beyond its margin.
    EXPECT_NEAR(field.sweptDistance({3.0, 3.5}, {10.0, 0.0}, 0.0, 0.3, &gp, &gv), 0.4, 1e-12);
    EXPECT_NEAR(gp.y(), -1.0, 1e-12);
    // Through the pillar: negative, with a gradient that pushes out.
    EXPECT_LT(field.sweptDistance({3.0, 4.5}, {10.0, 0.0}, 0.0, 0.3, &gp, &gv), -0.1);
    EXPECT_GT(gp.norm(), 0.5);
    // No obstacle at all: +inf, and a hinge on it is inactive.
    const AnalyticTimedEsdf empty{world::MovingObstacles(), world::StaticObstacles()};
    EXPECT_TRUE(std::isinf(empty.distance({1.0, 1.0}, 0.0, &gp)));
    EXPECT_EQ(gp.norm(), 0.0);
}

TEST(GridTimedEsdf, AgreesWithTheAnalyticFieldWithinTheResolution)
{
    std::mt19937_64 engine(3);
    std::uniform_real_distribution<double> position(0.5, 9.5);
    const world::MovingObstacles obstacles = stplan::test::randomObstacles(engine, 12, 0.4);
    const world::StaticObstacles pillars = onePillar();
    const std::vector<double> times{0.0, 0.5, 1.0};
    GridTimedEsdf::Options options;
    options.resolution = 0.05;
    const GridTimedEsdf grid({0.0, 0.0}, {10.0, 10.0}, obstacles, pillars, times, options);
    const AnalyticTimedEsdf exact(obstacles, pillars);
    EXPECT_EQ(grid.columns(), 200);
    for (int trial = 0; trial < 2000; ++trial)
    {
        const Eigen::Vector2d p(position(engine), position(engine));
        const double t = times[trial % 3];
        const double reference = exact.distance(p, t, nullptr);
        if (reference > 3.0)
            continue;  // far from everything the transform is exact too, but the check is about the obstacles
        // Outside, both are the distance to the nearest obstacle; inside overlapping discs the transform measures
        // the depth into their union, which the per-disc minimum does not, so only the sign is compared there.
        if (reference >= 0.0)
        {
            EXPECT_NEAR(grid.distance(p, t, nullptr), reference, 1.5 * options.resolution) << trial;
        }
        else
        {
            EXPECT_LT(grid.distance(p, t, nullptr), 1.5 * options.resolution) << trial;
        }
    }
}

TEST(GridTimedEsdf, InterpolatesLinearlyBetweenSlices)
{
    world::ObstacleTrack walker(1, 0.5);
    walker.addSample(0.0, {2.0, 5.0});
    walker.setTailVelocity({1.0, 0.0});
    const GridTimedEsdf grid({0.0, 0.0}, {10.0, 10.0}, world::MovingObstacles({walker}), world::StaticObstacles(),
                             {0.0, 1.0}, GridTimedEsdf::Options());
    const Eigen::Vector2d p(6.0, 5.0);
    const double d0 = grid.distance(p, 0.0, nullptr);
    const double d1 = grid.distance(p, 1.0, nullptr);
    EXPECT_NEAR(d0, 3.5, 0.1);
    EXPECT_NEAR(d1, 2.5, 0.1);
    EXPECT_NEAR(grid.distance(p, 0.25, nullptr), 0.75 * d0 + 0.25 * d1, 1e-12);
    EXPECT_EQ(grid.distance(p, -3.0, nullptr), d0);  // held before the first slice
    EXPECT_EQ(grid.distance(p, 7.0, nullptr), d1);   // and after the last
}

TEST(GridTimedEsdf, RefusesMoreCellsThanItsCapsBeforeAllocatingThem)
{
    const world::MovingObstacles none;
    const world::StaticObstacles noWalls;
    // 300 m x 300 m at 0.1 m: 9e6 cells in one slice.
    const std::string perSlice = exceptionOf(
        [&] { GridTimedEsdf({0.0, 0.0}, {300.0, 300.0}, none, noWalls, {0.0}, GridTimedEsdf::Options()); });
    EXPECT_NE(perSlice.find("cells per slice, more than 4e6"), std::string::npos) << perSlice;
    // 100 m x 100 m (1e6 cells) is allowed in one slice, not in 201.
    EXPECT_EQ(exceptionOf([&]
                          { GridTimedEsdf({0.0, 0.0}, {100.0, 100.0}, none, noWalls, {0.0}, GridTimedEsdf::Options()); }),
              "(no error)");
    std::vector<double> times(201);
    for (std::size_t k = 0; k < times.size(); ++k)
        times[k] = 0.1 * static_cast<double>(k);
    const std::string total = exceptionOf(
        [&] { GridTimedEsdf({0.0, 0.0}, {100.0, 100.0}, none, noWalls, times, GridTimedEsdf::Options()); });
    EXPECT_NE(total.find("slices, more than 2e8"), std::string::npos) << total;
}

TEST(AnalyticTimedEsdf, BoundedQueriesAgreeBelowTheBoundAndStayAtOrAboveItElsewhere)
{
    std::mt19937_64 engine(7);
    std::uniform_real_distribution<double> position(0.0, 10.0);
    std::uniform_real_distribution<double> velocity(-1.8, 1.8);
    std::uniform_real_distribution<double> time(0.0, 5.0);
    std::uniform_real_distribution<double> bound(-0.2, 1.0);
    const world::MovingObstacles obstacles = stplan::test::randomObstacles(engine, 20, 0.4);
    for (const auto query : {AnalyticTimedEsdf::SweptQuery::SEGMENT, AnalyticTimedEsdf::SweptQuery::SYNCHRONIZED})
    {
        AnalyticTimedEsdf::Options options;
        options.sweptQuery = query;
        AnalyticTimedEsdf field(obstacles, onePillar(), options);
        field.setSlices({0.0, 0.1, 0.2}, {0.1, 0.1, 0.0});
        int below = 0;
        int above = 0;
        for (int trial = 0; trial < 2000; ++trial)
        {
            const Eigen::Vector2d p(position(engine), position(engine));
            const Eigen::Vector2d v(velocity(engine), velocity(engine));
            const double t = trial % 3 == 0 ? 0.1 * (trial % 9 / 3) : time(engine);
            const double d = trial % 3 == 0 ? (t < 0.15 ? 0.1 : 0.0) : 0.1 + 0.3 * (trial % 4) / 3.0;
            const double b = bound(engine);
            Eigen::Vector2d g;
            Eigen::Vector2d gb;
            const double exact = field.distance(p, t, &g);
            const double bounded = field.distanceBelow(p, t, b, &gb);
            Eigen::Vector2d gp;
            Eigen::Vector2d gv;
            Eigen::Vector2d gpb;
            Eigen::Vector2d gvb;
            const double swept = field.sweptDistance(p, v, t, d, &gp, &gv);
            const double sweptBounded = field.sweptDistanceBelow(p, v, t, d, b, &gpb, &gvb);
            if (exact < b)
            {
                ++below;
                EXPECT_EQ(bounded, exact) << trial;
                EXPECT_EQ(gb, g) << trial;
            }
            else
            {
                ++above;
                EXPECT_GE(bounded, b) << trial;
                EXPECT_EQ(gb, Eigen::Vector2d::Zero()) << trial;
            }
            if (swept < b)
            {
                EXPECT_EQ(sweptBounded, swept) << trial;
                EXPECT_EQ(gpb, gp) << trial;
                EXPECT_EQ(gvb, gv) << trial;
            }
            else
            {
                EXPECT_GE(sweptBounded, b) << trial;
                EXPECT_EQ(gpb, Eigen::Vector2d::Zero()) << trial;
                EXPECT_EQ(gvb, Eigen::Vector2d::Zero()) << trial;
            }
        }
        EXPECT_GT(below, 100);
        EXPECT_GT(above, 100);
    }
}

TEST(AnalyticTimedEsdf, CachedBoundedQueriesReadOnlyNearbyCellsAndAgreeWithUncachedOnes)
{
    // 300 discs over 40 m x 40 m (the slices' grids have many cells), queries inside, at the edge and far outside;
    // a field with cached slices (grids) against one without (every obstacle read), bit for bit.
    std::mt19937_64 engine(17);
    std::uniform_real_distribution<double> where(-5.0, 45.0);
    std::uniform_real_distribution<double> spot(0.0, 40.0);
    std::uniform_real_distribution<double> velocity(-1.5, 1.5);
    std::uniform_real_distribution<double> bound(-0.3, 1.5);
    world::MovingObstacles obstacles;
    for (int i = 0; i < 300; ++i)
        obstacles.add(stplan::test::movingDisc(i, {spot(engine), spot(engine)}, {velocity(engine), velocity(engine)},
                                               0.2 + 0.1 * (i % 4)));
    for (const auto query : {AnalyticTimedEsdf::SweptQuery::SEGMENT, AnalyticTimedEsdf::SweptQuery::SYNCHRONIZED})
    {
        AnalyticTimedEsdf::Options options;
        options.sweptQuery = query;
        AnalyticTimedEsdf cached(obstacles, world::StaticObstacles(), options);
        const AnalyticTimedEsdf direct(obstacles, world::StaticObstacles(), options);
        cached.setSlices({0.0, 0.2, 0.4}, {0.2, 0.2, 0.2});
        int belowBound = 0;
        for (int trial = 0; trial < 3000; ++trial)
        {
            const Eigen::Vector2d p(where(engine), where(engine));
            const Eigen::Vector2d v(velocity(engine), velocity(engine));
            const double t = 0.2 * (trial % 3);
            const double b = bound(engine);
            Eigen::Vector2d g1, g2, gp1, gp2, gv1, gv2;
            const double d1 = cached.distanceBelow(p, t, b, &g1);
            const double d2 = direct.distanceBelow(p, t, b, &g2);
            ASSERT_EQ(d1, d2) << trial;
            ASSERT_EQ(g1, g2) << trial;
            const double s1 = cached.sweptDistanceBelow(p, v, t, 0.2, b, &gp1, &gv1);
            const double s2 = direct.sweptDistanceBelow(p, v, t, 0.2, b, &gp2, &gv2);
            ASSERT_EQ(s1, s2) << trial;
            ASSERT_EQ(gp1, gp2) << trial;
            ASSERT_EQ(gv1, gv2) << trial;
            belowBound += d1 < b ? 1 : 0;
        }
        EXPECT_GT(belowBound, 300);
        EXPECT_LT(belowBound, 2700);
    }
}
