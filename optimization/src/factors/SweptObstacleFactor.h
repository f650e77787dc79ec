#pragma once

#include <ceres/sized_cost_function.h>

#include "stplan/optimization/TimedEsdf.h"

namespace stplan::optimization
{
/** \brief The Timed-ESDF likelihood of the motion that leaves a support state: the hinge on the swept distance of
    the paper's extended velocity obstacle, r = max(0, eps - d_swept(p, v, t, dt)) / sigma, where d_swept is the
    distance of the robot's segment p + v s, s in [0, dt], to the obstacles over [t, t + dt]
    (TimedEsdf::sweptDistance). Parameter blocks: p, v (2 each); 1 residual; dr/dp = -grad_p d / sigma,
    dr/dv = -grad_v d / sigma while active. This is the term that keeps the trajectory safe between support states,
    where the point term alone is blind. */
class SweptObstacleFactor final : public ceres::SizedCostFunction<1, 2, 2>
{
public:
    /** \brief field must outlive the cost function; t in s; duration dt >= 0 in s; eps >= 0 and sigma > 0 in m. */
    static ceres::CostFunction *create(const TimedEsdf *field, double t, double duration, double eps, double sigma);

    SweptObstacleFactor(const TimedEsdf *field, double t, double duration, double eps, double sigma);
    bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

private:
    const TimedEsdf *field_;
    double t_;
    double duration_;
    double eps_;
    double sigma_;
};
}  // namespace stplan::optimization
