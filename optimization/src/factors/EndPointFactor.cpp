#include "factors/EndPointFactor.h"

#include <cassert>
#include <cmath>

namespace stplan::optimization
{
ceres::CostFunction *EndPointFactor::create(const Eigen::Vector2d &target, double sigma)
{
    return new EndPointFactor(target, sigma);
}

EndPointFactor::EndPointFactor(const Eigen::Vector2d &target, double sigma) : target_(target), sigma_(sigma)
{
    assert(sigma_ > 0.0);
}

bool EndPointFactor::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
{
    const double *p = parameters[0];
    residuals[0] = (p[0] - target_.x()) / sigma_;
    residuals[1] = (p[1] - target_.y()) / sigma_;
    if (jacobians != nullptr && jacobians[0] != nullptr)
    {
        jacobians[0][0] = 1.0 / sigma_;
        jacobians[0][1] = 0.0;
        jacobians[0][2] = 0.0;
        jacobians[0][3] = 1.0 / sigma_;
    }
    return std::isfinite(residuals[0]) && std::isfinite(residuals[1]);
}
}  // namespace stplan::optimization
