#include "factors/PointObstacleFactor.h"

#include <cassert>
#include <cmath>

namespace stplan::optimization
{
ceres::CostFunction *PointObstacleFactor::create(const TimedEsdf *field, double t, double eps, double sigma)
{
    return new PointObstacleFactor(field, t, eps, sigma);
}

PointObstacleFactor::PointObstacleFactor(const TimedEsdf *field, double t, double eps, double sigma)
    : field_(field), t_(t), eps_(eps), sigma_(sigma)
{
    assert(field_ != nullptr && sigma_ > 0.0);
}

bool PointObstacleFactor::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
{
    const Eigen::Map<const Eigen::Vector2d> p(parameters[0]);
    if (!p.allFinite())
        return false;
    Eigen::Vector2d gradient;
    const double d = field_->distanceBelow(p, t_, eps_, &gradient);
    const bool active = d < eps_;
    residuals[0] = active ? (eps_ - d) / sigma_ : 0.0;
    if (jacobians != nullptr && jacobians[0] != nullptr)
    {
        jacobians[0][0] = active ? -gradient.x() / sigma_ : 0.0;
        jacobians[0][1] = active ? -gradient.y() / sigma_ : 0.0;
    }
    return std::isfinite(residuals[0]);
}
}  // namespace stplan::optimization
