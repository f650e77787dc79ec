#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "stplan/optimization/GpPrior.h"
#include "stplan/world/Exception.h"

using stplan::optimization::GpPrior;

TEST(GpPrior, TransitionAndCovarianceAreTheConstantVelocityModel)
{
    const double dt = 0.1;
    const GpPrior::Matrix4 phi = GpPrior::transition(dt);
    GpPrior::Vector4 xi;
    xi << 1.0, 2.0, 0.5, -1.5;
    const GpPrior::Vector4 next = phi * xi;
    EXPECT_NEAR(next[0], 1.05, 1e-15);
    EXPECT_NEAR(next[1], 1.85, 1e-15);
    EXPECT_EQ(next[2], 0.5);
    EXPECT_EQ(next[3], -1.5);
    Eigen::Matrix2d qc;
    qc << 0.7, 0.2, 0.2, 0.4;
    const GpPrior prior(qc);
    const GpPrior::Matrix4 q = prior.covariance(dt);
    EXPECT_NEAR(q(0, 0), dt * dt * dt / 3.0 * 0.7, 1e-15);
    EXPECT_NEAR(q(0, 3), dt * dt / 2.0 * 0.2, 1e-15);
    EXPECT_NEAR(q(2, 2), dt * 0.7, 1e-15);
}

TEST(GpPrior, InformationIsTheInverseOfTheCovarianceAndWhiteningItsSquareRoot)
{
    Eigen::Matrix2d qc;
    qc << 1.3, -0.4, -0.4, 0.6;
    const GpPrior prior(qc);
    for (const double dt : {0.01, 0.1, 0.15, 1.0})
    {
        const GpPrior::Matrix4 info = prior.information(dt);
        const GpPrior::Matrix4 product = prior.covariance(dt) * info;
        EXPECT_TRUE(product.isApprox(GpPrior::Matrix4::Identity(), 1e-9)) << dt << "\n" << product;
        const GpPrior::Matrix4 w = prior.whitening(dt);
        EXPECT_TRUE((w.transpose() * w).isApprox(info, 1e-9)) << dt;
    }
}

TEST(GpPrior, CostIsZeroAtConstantVelocityAndHalfSquaredAccelerationOverQcWhenAccelerating)
{
    const double qc = 0.5;
    const GpPrior prior(qc);
    const double dt = 0.2;
    GpPrior::Vector4 a;
    a << 0.0, 0.0, 1.0, -0.5;
    EXPECT_NEAR(prior.cost(a, GpPrior::transition(dt) * a, dt), 0.0, 1e-20);
    // Constant acceleration acc over dt: e = -(acc dt^2 / 2, acc dt), and the cost is exactly 1/2 |acc|^2 dt / qc.
    const Eigen::Vector2d acc(2.0, -1.0);
    GpPrior::Vector4 b;
    b.head<2>() = a.head<2>() + a.tail<2>() * dt + 0.5 * acc * dt * dt;
    b.tail<2>() = a.tail<2>() + acc * dt;
    EXPECT_NEAR(prior.cost(a, b, dt), 0.5 * acc.squaredNorm() * dt / qc, 1e-12);
}

TEST(GpPrior, RejectsADensityThatIsNotPositiveDefinite)
{
    EXPECT_THROW(GpPrior(0.0), stplan::world::Exception);
    EXPECT_THROW(GpPrior(-1.0), stplan::world::Exception);
    Eigen::Matrix2d indefinite;
    indefinite << 1.0, 2.0, 2.0, 1.0;
    EXPECT_THROW(GpPrior{indefinite}, stplan::world::Exception);
    Eigen::Matrix2d asymmetric;
    asymmetric << 1.0, 0.1, 0.0, 1.0;
    EXPECT_THROW(GpPrior{asymmetric}, stplan::world::Exception);
}
