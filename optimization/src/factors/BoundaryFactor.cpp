#include "factors/BoundaryFactor.h"

#include <algorithm>
#include <cassert>

namespace stplan::optimization
{
ceres::CostFunction *BoundaryFactor::create(const world::WorkspaceBoundary &boundary, double eps, double sigma)
{
    return new BoundaryFactor(boundary, {eps, sigma}, {eps, sigma}, 1);
}

ceres::CostFunction *BoundaryFactor::create(const world::WorkspaceBoundary &boundary, Hinge first, Hinge second)
{
    return new BoundaryFactor(boundary, first, second, 2);
}

BoundaryFactor::BoundaryFactor(const world::WorkspaceBoundary &boundary, Hinge first, Hinge second, int hinges)
    : boundary_(boundary), hinges_{first, second}
{
    assert(first.sigma > 0.0 && second.sigma > 0.0);
    set_num_residuals(hinges);
    mutable_parameter_block_sizes()->push_back(2);
}

bool BoundaryFactor::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
{
    const Eigen::Map<const Eigen::Vector2d> p(parameters[0]);
    if (!p.allFinite())
        return false;
    const double b = boundary_.signedDistance(p);
    const bool wantJacobian = jacobians != nullptr && jacobians[0] != nullptr;
    // The gradient once, if any hinge is active (a single hinge is stored twice, so both entries count).
    const Eigen::Vector2d g = wantJacobian && b < std::max(hinges_[0].eps, hinges_[1].eps)
                                  ? Eigen::Vector2d(boundary_.signedDistanceGradient(p))
                                  : Eigen::Vector2d::Zero();
    for (int k = 0; k < num_residuals(); ++k)
    {
        const Hinge &h = hinges_[k];
        const bool active = b < h.eps;
        residuals[k] = active ? (h.eps - b) / h.sigma : 0.0;
        if (wantJacobian)
        {
            jacobians[0][2 * k] = active ? -g.x() / h.sigma : 0.0;
            jacobians[0][2 * k + 1] = active ? -g.y() / h.sigma : 0.0;
        }
    }
    return true;
}
}  // namespace stplan::optimization
