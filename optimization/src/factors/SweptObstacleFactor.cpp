#include "factors/SweptObstacleFactor.h"

#include <cassert>
#include <cmath>

namespace stplan::optimization
{
ceres::CostFunction *SweptObstacleFactor::create(const TimedEsdf *field, double t, double duration, double eps,
                                                 double sigma)
{
    return new SweptObstacleFactor(field, t, duration, eps, sigma);
}

SweptObstacleFactor::SweptObstacleFactor(const TimedEsdf *field, double t, double duration, double eps, double sigma)
    : field_(field), t_(t), duration_(duration), eps_(eps), sigma_(sigma)
{
    assert(field_ != nullptr && sigma_ > 0.0 && duration_ >= 0.0);
}

bool SweptObstacleFactor::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
{
    const Eigen::Map<const Eigen::Vector2d> p(parameters[0]);
    const Eigen::Map<const Eigen::Vector2d> v(parameters[1]);
    if (!p.allFinite() || !v.allFinite())
        return false;
    Eigen::Vector2d gp;
    Eigen::Vector2d gv;
    const double d = field_->sweptDistanceBelow(p, v, t_, duration_, eps_, &gp, &gv);
    const bool active = d < eps_;
    residuals[0] = active ? (eps_ - d) / sigma_ : 0.0;
    if (jacobians != nullptr)
    {
        if (jacobians[0] != nullptr)
        {
            jacobians[0][0] = active ? -gp.x() / sigma_ : 0.0;
            jacobians[0][1] = active ? -gp.y() / sigma_ : 0.0;
        }
        if (jacobians[1] != nullptr)
        {
            jacobians[1][0] = active ? -gv.x() / sigma_ : 0.0;
            jacobians[1][1] = active ? -gv.y() / sigma_ : 0.0;
        }
    }
    return std::isfinite(residuals[0]);
}
}  // namespace stplan::optimization
