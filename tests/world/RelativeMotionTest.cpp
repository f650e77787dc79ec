#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "stplan/world/RelativeMotion.h"

using namespace stplan::world::relative_motion;

TEST(RelativeMotion, MinimumDistanceOfHeadOnPassIsZero)
{
    EXPECT_NEAR(minimumDistance({-1.0, 0.0}, {1.0, 0.0}, 2.0), 0.0, 1e-15);
    EXPECT_NEAR(closestApproachTime({-1.0, 0.0}, {1.0, 0.0}, 2.0), 1.0, 1e-15);
}

TEST(RelativeMotion, MinimumDistanceClampsToTheInterval)
{
    // Closest approach at tau = 1 lies beyond duration 0.5: the minimum is at the end.
    EXPECT_NEAR(minimumDistance({-1.0, 0.5}, {1.0, 0.0}, 0.5), std::hypot(0.5, 0.5), 1e-15);
    // Moving apart: the minimum is at the start.
    EXPECT_NEAR(minimumDistance({1.0, 0.0}, {1.0, 0.0}, 3.0), 1.0, 1e-15);
    // No relative motion.
    EXPECT_NEAR(minimumDistance({0.3, 0.4}, {0.0, 0.0}, 3.0), 0.5, 1e-15);
}

TEST(RelativeMotion, FirstTimeWithinSolvesTheQuadratic)
{
    // |(-2 + tau, 0)| < 1 first at tau = 1.
    EXPECT_NEAR(firstTimeWithin({-2.0, 0.0}, {1.0, 0.0}, 5.0, 1.0), 1.0, 1e-12);
    // Starts inside.
    EXPECT_EQ(firstTimeWithin({0.5, 0.0}, {1.0, 0.0}, 5.0, 1.0), 0.0);
    // Grazing at exactly the radius is not a contact.
    EXPECT_TRUE(std::isinf(firstTimeWithin({-2.0, 1.0}, {1.0, 0.0}, 5.0, 1.0)));
    // The contact happens after the interval.
    EXPECT_TRUE(std::isinf(firstTimeWithin({-2.0, 0.0}, {1.0, 0.0}, 0.9, 1.0)));
}

TEST(RelativeMotion, AgreesWithDenseSamplingOnRandomInputs)
{
    std::mt19937_64 engine(7);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (int i = 0; i < 2000; ++i)
    {
        const Eigen::Vector2d offset(u(engine), u(engine));
        const Eigen::Vector2d rate(u(engine), u(engine));
        const double duration = 0.5 * (u(engine) + 3.0);
        double sampled = std::numeric_limits<double>::infinity();
        for (int k = 0; k <= 10000; ++k)
            sampled = std::min(sampled, (offset + rate * (duration * k / 10000.0)).norm());
        const double exact = minimumDistance(offset, rate, duration);
        EXPECT_LE(axisSeparation(offset, rate, duration), exact + 1e-12);  // the broad phase's bound
        EXPECT_LE(exact, sampled + 1e-12);
        EXPECT_GE(exact, sampled - 1e-5);
        const double radius = 1.0;
        const double first = firstTimeWithin(offset, rate, duration, radius);
        if (sampled < radius - 1e-5)
        {
            ASSERT_TRUE(std::isfinite(first));
        }
        if (std::isfinite(first))
        {
            EXPECT_GE(first, 0.0);
            EXPECT_LE(first, duration);
            EXPECT_NEAR((offset + rate * first).norm(), std::min(radius, offset.norm()), 1e-9);
        }
    }
}

TEST(RelativeMotion, AxisSeparationIsTheLeastGapAlongTheFartherAxis)
{
    EXPECT_DOUBLE_EQ(axisSeparation({3.0, 0.0}, {-1.0, 0.0}, 2.0), 1.0);  // x from 3 to 1
    EXPECT_DOUBLE_EQ(axisSeparation({3.0, 0.0}, {-2.0, 0.0}, 2.0), 0.0);  // x crosses 0
    EXPECT_DOUBLE_EQ(axisSeparation({1.0, -2.5}, {1.0, 0.5}, 1.0), 2.0);  // y from -2.5 to -2, x from 1 to 2
    EXPECT_DOUBLE_EQ(axisSeparation({0.0, 0.0}, {0.0, 0.0}, 1.0), 0.0);
    // Along one axis it is exact: parallel to the other axis, the distance is the gap.
    EXPECT_DOUBLE_EQ(axisSeparation({-1.0, 0.7}, {2.0, 0.0}, 1.0), minimumDistance({-1.0, 0.7}, {2.0, 0.0}, 1.0));
}
