#pragma once

#include <ceres/sized_cost_function.h>

#include "stplan/optimization/TimedEsdf.h"

namespace stplan::optimization
{
/** \brief The Timed-ESDF obstacle likelihood at one support state (Zhu et al. Eq. (10)-(11)):
    r = h / sigma with the hinge h = max(0, eps - d(p, t)), so that 1/2 r^2 = 1/2 h^2 / sigma^2. Parameter block: p
    (2); 1 residual; dr/dp = -grad d / sigma while the hinge is active, 0 otherwise.

    eps (m) is the clearance beyond the safe distance that the optimizer asks for; sigma (m) how hard it asks:
    a smaller sigma weighs an intrusion of h metres as much as a larger deviation from the prior. */
class PointObstacleFactor final : public ceres::SizedCostFunction<1, 2>
{
public:
    /** \brief field must outlive the cost function; t in s; eps >= 0 and sigma > 0 in m. */
    static ceres::CostFunction *create(const TimedEsdf *field, double t, double eps, double sigma);

    PointObstacleFactor(const TimedEsdf *field, double t, double eps, double sigma);
    bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

private:
    const TimedEsdf *field_;
    double t_;
    double eps_;
    double sigma_;
};
}  // namespace stplan::optimization
