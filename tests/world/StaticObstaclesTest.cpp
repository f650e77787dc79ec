#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "stplan/ompl_ext/StateTimeMotionValidator.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/world/Exception.h"
#include "stplan/world/StaticObstacles.h"

using namespace stplan::ext;
using namespace stplan::world;
using stplan::spaces::StateTimeSpace;

namespace
{
/** An L-shaped (non-convex) polygon. */
StaticPolygon lShape(double margin)
{
    return StaticPolygon({{2.0, 2.0}, {6.0, 2.0}, {6.0, 3.0}, {3.0, 3.0}, {3.0, 6.0}, {2.0, 6.0}}, margin);
}

/** Dense-sampling reference for the segment queries. */
double sampledMinimum(const StaticPolygon &polygon, const Eigen::Vector2d &p0, const Eigen::Vector2d &p1, int n)
{
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= n; ++k)
        best = std::min(best, polygon.clearance(p0 + (p1 - p0) * (static_cast<double>(k) / n)));
    return best;
}
}  // namespace

TEST(StaticPolygon, RejectsBadPolygons)
{
    EXPECT_THROW(StaticPolygon({{0, 0}, {1, 0}}), stplan::world::Exception);                  // too few vertices
    EXPECT_THROW(StaticPolygon({{0, 0}, {1, 0}, {2, 0}}), stplan::world::Exception);          // no area
    EXPECT_THROW(StaticPolygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), stplan::world::Exception);  // a bow tie
    EXPECT_THROW(StaticPolygon({{0, 0}, {1, 0}, {1, 1}}, -0.1), stplan::world::Exception);    // negative margin
    EXPECT_THROW(StaticPolygon({{0, 0}, {1, 0}, {1, 0}, {1, 1}}), stplan::world::Exception);  // repeated vertex
    EXPECT_NO_THROW(StaticPolygon({{0, 0}, {0, 1}, {1, 1}, {1, 0}}));                         // clockwise is fine
}

TEST(StaticPolygon, SignedDistanceMatchesTheGeometry)
{
    const StaticPolygon polygon = lShape(0.0);
    Eigen::Vector2d g;
    EXPECT_NEAR(polygon.signedDistance({4.0, 1.0}, &g), 1.0, 1e-12);  // below the foot
    EXPECT_NEAR(g.y(), -1.0, 1e-12);
    EXPECT_NEAR(polygon.signedDistance({2.5, 4.0}, &g), -0.5, 1e-12);  // inside the upright, 0.5 from both sides
    EXPECT_NEAR(polygon.signedDistance({4.0, 4.0}), 1.0, 1e-12);       // in the notch: 1 from the inner corner
    EXPECT_FALSE(polygon.contains({4.0, 4.0}));
    EXPECT_TRUE(polygon.contains({2.5, 2.5}));
    EXPECT_FALSE(polygon.contains({2.0, 4.0}));  // the border is outside
    EXPECT_EQ(polygon.signedDistance({2.0, 4.0}), 0.0);
}

TEST(StaticPolygon, SegmentQueriesAgreeWithDenseSamplingOnRandomSegments)
{
    std::mt19937_64 engine(3);
    std::uniform_real_distribution<double> position(0.0, 8.0);
    for (const double margin : {0.0, 0.3})
    {
        const StaticPolygon polygon = lShape(margin);
        for (int trial = 0; trial < 1000; ++trial)
        {
            const Eigen::Vector2d p0(position(engine), position(engine));
            const Eigen::Vector2d p1(position(engine), position(engine));
            const double exact = polygon.minimumClearance(p0, p1);
            const double sampled = sampledMinimum(polygon, p0, p1, 2000);
            // A sampled collision is always found; while clear, the value is the exact distance (the samples lie
            // above the true minimum by at most a step).
            if (sampled < -1e-9)
            {
                EXPECT_LT(exact, 0.0) << trial;
            }
            if (sampled > 1e-3)
            {
                EXPECT_NEAR(exact, sampled, 2e-3) << trial;
            }
            const double first = polygon.firstContactFraction(p0, p1);
            if (polygon.clearance(p0) < 0.0)
            {
                EXPECT_EQ(first, 0.0);
            }
            else if (std::isinf(first))
            {
                EXPECT_GE(exact, 0.0) << trial;
            }
            else
            {
                // Clear before the contact, in collision just after it, and the boolean test agrees.
                EXPECT_LT(exact, 0.0) << trial;
                EXPECT_GE(polygon.minimumClearance(p0, p0 + (p1 - p0) * std::max(0.0, first - 1e-9)), -1e-6) << trial;
                EXPECT_LT(polygon.clearance(p0 + (p1 - p0) * std::min(1.0, first + 1e-6)), 1e-6) << trial;
            }
        }
    }
}

TEST(StaticObstacles, MotionValidatorAndValidityCheckerHonourThem)
{
    StateTimeSetup setup(WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}), RobotLimits{1.8, 0.3});
    StaticObstacles walls;
    walls.add(StaticPolygon({{4.0, 4.0}, {6.0, 4.0}, {6.0, 6.0}, {4.0, 6.0}}, 0.1));
    setup.getEnvironment()->setStaticObstacles(walls);
    const auto &si = setup.getSpaceInformation();
    ompl::base::ScopedState<StateTimeSpace> a(setup.getStateTimeSpace());
    ompl::base::ScopedState<StateTimeSpace> b(setup.getStateTimeSpace());
    a->set({1.0, 5.0}, {1.5, 0.0}, 0.0);
    b->set({9.0, 5.0}, {1.5, 0.0}, 8.0 / 1.5);
    EXPECT_TRUE(si->isValid(a.get()));
    EXPECT_FALSE(si->checkMotion(a.get(), b.get()));
    std::pair<ompl::base::State *, double> lastValid(si->allocState(), 0.0);
    EXPECT_FALSE(si->checkMotion(a.get(), b.get(), lastValid));
    EXPECT_NEAR(lastValid.second, (3.9 - 1.0) / 8.0, 1e-6);  // the wall plus its margin starts at x = 3.9
    si->freeState(lastValid.first);
    // Passing 0.1 m beyond the margin is valid, and the validator reports that clearance.
    a->set({1.0, 6.2}, {1.5, 0.0}, 0.0);
    b->set({9.0, 6.2}, {1.5, 0.0}, 8.0 / 1.5);
    EXPECT_TRUE(si->checkMotion(a.get(), b.get()));
    const auto *validator = dynamic_cast<const StateTimeMotionValidator *>(si->getMotionValidator().get());
    ASSERT_NE(validator, nullptr);
    EXPECT_NEAR(validator->minimumClearance(a.get(), b.get()), 0.1, 1e-12);
    a->set({5.0, 6.05}, {0.0, 0.0}, 0.0);
    EXPECT_FALSE(si->isValid(a.get()));  // within the margin
    EXPECT_NEAR(si->getStateValidityChecker()->clearance(a.get()), -0.05, 1e-12);
}
