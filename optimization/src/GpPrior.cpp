#include "stplan/optimization/GpPrior.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "stplan/world/Exception.h"

namespace stplan::optimization
{
GpPrior::GpPrior(const Eigen::Matrix2d &qc) : qc_(qc)
{
    if (!qc.allFinite() || std::abs(qc(0, 1) - qc(1, 0)) > 1e-12 * qc.cwiseAbs().maxCoeff())
        throw world::Exception("GpPrior: Qc must be finite and symmetric");
    Eigen::LLT<Eigen::Matrix2d> llt(qc);
    if (llt.info() != Eigen::Success || !(qc(0, 0) > 0.0) || !(qc.determinant() > 0.0))
        throw world::Exception("GpPrior: Qc must be positive definite");
    qcInverse_ = qc.inverse();
}

GpPrior::GpPrior(double qc) : GpPrior(Eigen::Matrix2d(qc * Eigen::Matrix2d::Identity())) {}

GpPrior::Matrix4 GpPrior::transition(double dt)
{
    Matrix4 phi = Matrix4::Identity();
    phi.block<2, 2>(0, 2) = dt * Eigen::Matrix2d::Identity();
    return phi;
}

GpPrior::Matrix4 GpPrior::covariance(double dt) const
{
    Matrix4 q;
    q.block<2, 2>(0, 0) = dt * dt * dt / 3.0 * qc_;
    q.block<2, 2>(0, 2) = dt * dt / 2.0 * qc_;
    q.block<2, 2>(2, 0) = dt * dt / 2.0 * qc_;
    q.block<2, 2>(2, 2) = dt * qc_;
    return q;
}

GpPrior::Matrix4 GpPrior::information(double dt) const
{
    Matrix4 info;
    info.block<2, 2>(0, 0) = 12.0 / (dt * dt * dt) * qcInverse_;
    info.block<2, 2>(0, 2) = -6.0 / (dt * dt) * qcInverse_;
    info.block<2, 2>(2, 0) = -6.0 / (dt * dt) * qcInverse_;
    info.block<2, 2>(2, 2) = 4.0 / dt * qcInverse_;
    return info;
}

GpPrior::Matrix4 GpPrior::whitening(double dt) const
{
    // information = L L^T, so W = L^T satisfies W^T W = information.
    const Matrix4 info = information(dt);
    return Eigen::LLT<Matrix4>(info).matrixU();
}

GpPrior::Vector4 GpPrior::error(const Vector4 &previous, const Vector4 &next, double dt)
{
    return transition(dt) * previous - next;
}

double GpPrior::cost(const Vector4 &previous, const Vector4 &next, double dt) const
{
    const Vector4 e = error(previous, next, dt);
    return 0.5 * e.dot(information(dt) * e);
}
}  // namespace stplan::optimization
