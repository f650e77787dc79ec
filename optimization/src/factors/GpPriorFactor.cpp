#include "factors/GpPriorFactor.h"

#include <Eigen/Core>

namespace stplan::optimization
{
ceres::CostFunction *GpPriorFactor::create(const GpPrior &prior, double dt)
{
    return new GpPriorFactor(prior, dt);
}

GpPriorFactor::GpPriorFactor(const GpPrior &prior, double dt) : dt_(dt), whitening_(prior.whitening(dt)) {}

bool GpPriorFactor::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
{
    const Eigen::Map<const Eigen::Vector2d> p0(parameters[0]);
    const Eigen::Map<const Eigen::Vector2d> v0(parameters[1]);
    const Eigen::Map<const Eigen::Vector2d> p1(parameters[2]);
    const Eigen::Map<const Eigen::Vector2d> v1(parameters[3]);
    GpPrior::Vector4 e;
    e.head<2>() = p0 + dt_ * v0 - p1;
    e.tail<2>() = v0 - v1;
    if (!e.allFinite())
        return false;
    Eigen::Map<GpPrior::Vector4> r(residuals);
    r = whitening_ * e;
    if (jacobians == nullptr)
        return true;
    using Jacobian = Eigen::Matrix<double, 4, 2, Eigen::RowMajor>;
    const Eigen::Matrix<double, 4, 2> wp = whitening_.leftCols<2>();   // W [I; 0]
    const Eigen::Matrix<double, 4, 2> wv = whitening_.rightCols<2>();  // W [0; I]
    const double dt = dt_;
    auto write = [&](int block, const Eigen::Matrix<double, 4, 2> &value)
    {
        if (jacobians[block] != nullptr)
        {
            Eigen::Map<Jacobian> jacobian(jacobians[block]);
            jacobian = value;
        }
    };
    write(0, wp);
    write(1, dt * wp + wv);
    write(2, -wp);
    write(3, -wv);
    return true;
}
}  // namespace stplan::optimization
