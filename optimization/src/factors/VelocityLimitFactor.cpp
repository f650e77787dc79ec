#include "factors/VelocityLimitFactor.h"

#include <cassert>
#include <cmath>

namespace stplan::optimization
{
ceres::CostFunction *VelocityLimitFactor::create(double limit, double sigma)
{
    return new VelocityLimitFactor(limit, sigma);
}

VelocityLimitFactor::VelocityLimitFactor(double limit, double sigma) : limit_(limit), sigma_(sigma)
{
    assert(limit_ > 0.0 && sigma_ > 0.0);
}

bool VelocityLimitFactor::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
{
    const double *v = parameters[0];
    for (int k = 0; k < 2; ++k)
    {
        if (!std::isfinite(v[k]))
            return false;
        const double excess = std::abs(v[k]) - limit_;
        const bool active = excess > 0.0;
        residuals[k] = active ? excess / sigma_ : 0.0;
        if (jacobians != nullptr && jacobians[0] != nullptr)
        {
            // Row-major 2 x 2: row k is residual k.
            jacobians[0][2 * k + k] = active ? (v[k] > 0.0 ? 1.0 : -1.0) / sigma_ : 0.0;
            jacobians[0][2 * k + (1 - k)] = 0.0;
        }
    }
    return true;
}
}  // namespace stplan::optimization
