#include "factors/BoundaryFactor.h"

#include <cassert>

namespace stplan::optimization
{
ceres::CostFunction *BoundaryFactor::create(const ext::WorkspaceBoundary &boundary, double eps, double sigma)
{
    return new BoundaryFactor(boundary, eps, sigma);
}

BoundaryFactor::BoundaryFactor(const ext::WorkspaceBoundary &boundary, double eps, double sigma)
    : boundary_(boundary), eps_(eps), sigma_(sigma)
{
    assert(sigma_ > 0.0);
}

bool BoundaryFactor::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
{
    const Eigen::Map<const Eigen::Vector2d> p(parameters[0]);
    if (!p.allFinite())
        return false;
    const double b = boundary_.signedDistance(p);
    const bool active = b < eps_;
    residuals[0] = active ? (eps_ - b) / sigma_ : 0.0;
    if (jacobians != nullptr && jacobians[0] != nullptr)
    {
        const Eigen::Vector2d g =
            active ? Eigen::Vector2d(boundary_.signedDistanceGradient(p)) : Eigen::Vector2d::Zero();
        jacobians[0][0] = -g.x() / sigma_;
        jacobians[0][1] = -g.y() / sigma_;
    }
    return true;
}
}  // namespace stplan::optimization
