#include "factors/SegmentSpeedFactor.h"

#include <cassert>
#include <cmath>

namespace stplan::optimization
{
ceres::CostFunction *SegmentSpeedFactor::create(double dt, double limit, double sigma)
{
    return new SegmentSpeedFactor(dt, limit, sigma);
}

SegmentSpeedFactor::SegmentSpeedFactor(double dt, double limit, double sigma) : dt_(dt), limit_(limit), sigma_(sigma)
{
    assert(dt_ > 0.0 && limit_ > 0.0 && sigma_ > 0.0);
}

bool SegmentSpeedFactor::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
{
    const double *p0 = parameters[0];
    const double *p1 = parameters[1];
    for (int k = 0; k < 2; ++k)
    {
        const double u = (p1[k] - p0[k]) / dt_;
        if (!std::isfinite(u))
            return false;
        const double excess = std::abs(u) - limit_;
        const bool active = excess > 0.0;
        residuals[k] = active ? excess / sigma_ : 0.0;
        const double slope = active ? (u > 0.0 ? 1.0 : -1.0) / (sigma_ * dt_) : 0.0;
        if (jacobians != nullptr)
        {
            if (jacobians[0] != nullptr)
            {
                jacobians[0][2 * k + k] = -slope;
                jacobians[0][2 * k + (1 - k)] = 0.0;
            }
            if (jacobians[1] != nullptr)
            {
                jacobians[1][2 * k + k] = slope;
                jacobians[1][2 * k + (1 - k)] = 0.0;
            }
        }
    }
    return true;
}
}  // namespace stplan::optimization
