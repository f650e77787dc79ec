#include <gtest/gtest.h>

#include <random>

#include "stplan/world/Exception.h"
#include "stplan/world/WorkspaceBoundary.h"

using stplan::world::WorkspaceBoundary;

TEST(WorkspaceBoundary, RectangleContainsItsBorder)
{
    const auto box = WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0});
    EXPECT_TRUE(box.contains({0.0, 5.0}));
    EXPECT_TRUE(box.contains({10.0, 10.0}));
    EXPECT_FALSE(box.contains({-0.001, 5.0}));
    EXPECT_DOUBLE_EQ(box.signedDistance({1.0, 5.0}), 1.0);
    EXPECT_DOUBLE_EQ(box.signedDistance({-3.0, 14.0}), -5.0);
    EXPECT_DOUBLE_EQ(box.signedDistance({5.0, 12.0}), -2.0);
}

TEST(WorkspaceBoundary, CircleSignedDistance)
{
    const auto circle = WorkspaceBoundary::circle({1.0, 2.0}, 3.0);
    EXPECT_DOUBLE_EQ(circle.signedDistance({1.0, 2.0}), 3.0);
    EXPECT_DOUBLE_EQ(circle.signedDistance({4.0, 2.0}), 0.0);
    EXPECT_DOUBLE_EQ(circle.signedDistance({1.0, 7.0}), -2.0);
    EXPECT_TRUE(circle.contains({-2.0, 2.0}));
    EXPECT_EQ(circle.lowerCorner(), Eigen::Vector2d(-2.0, -1.0));
}

TEST(WorkspaceBoundary, GradientMatchesFiniteDifferences)
{
    std::mt19937_64 engine(3);
    std::uniform_real_distribution<double> u(-4.0, 14.0);
    const WorkspaceBoundary shapes[2] = {WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 8.0}),
                                         WorkspaceBoundary::circle({5.0, 5.0}, 4.0)};
    for (const auto &shape : shapes)
        for (int i = 0; i < 500; ++i)
        {
            const Eigen::Vector2d p(u(engine), u(engine));
            const double h = 1e-6;
            const Eigen::Vector2d numeric(
                (shape.signedDistance(p + Eigen::Vector2d(h, 0)) - shape.signedDistance(p - Eigen::Vector2d(h, 0))) /
                    (2 * h),
                (shape.signedDistance(p + Eigen::Vector2d(0, h)) - shape.signedDistance(p - Eigen::Vector2d(0, h))) /
                    (2 * h));
            // Skip the measure-zero ridges where the distance is not differentiable.
            if (std::abs(numeric.norm() - 1.0) > 1e-4)
                continue;
            EXPECT_NEAR((shape.signedDistanceGradient(p) - numeric).norm(), 0.0, 1e-5) << shape.describe();
        }
}

TEST(WorkspaceBoundary, InsideFractionFindsTheExit)
{
    const auto box = WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0});
    EXPECT_DOUBLE_EQ(box.insideFraction({5.0, 5.0}, {15.0, 5.0}), 0.5);
    EXPECT_DOUBLE_EQ(box.insideFraction({5.0, 5.0}, {6.0, 6.0}), 1.0);
    const auto circle = WorkspaceBoundary::circle({0.0, 0.0}, 1.0);
    EXPECT_NEAR(circle.insideFraction({0.0, 0.0}, {4.0, 0.0}), 0.25, 1e-15);
}

TEST(WorkspaceBoundary, RejectsDegenerateShapes)
{
    EXPECT_THROW(WorkspaceBoundary::rectangle({0.0, 0.0}, {0.0, 1.0}), stplan::world::Exception);
    EXPECT_THROW(WorkspaceBoundary::circle({0.0, 0.0}, 0.0), stplan::world::Exception);
    EXPECT_THROW(WorkspaceBoundary::circle({NAN, 0.0}, 1.0), stplan::world::Exception);
}
