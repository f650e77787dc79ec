#pragma once

#include <ceres/sized_cost_function.h>

#include "factors/SweptObstacleFactor.h"

namespace stplan::optimization
{
/** \brief The Timed-ESDF likelihood of the straight motion between two consecutive support states, the chord
    p_a -> p_b over [t, t + dt]: SweptObstacleFactor's hinge at p = p_a, v = (p_b - p_a) / dt. This is the motion
    the closed loop executes and the exact motion validator checks, so the term also covers the first motion, whose
    start xi_0 is fixed (the paper's term on p_i + v_i s has no free variable there).
    Parameter blocks: p_a, p_b (2 each); 1 residual. By the chain rule, dr/dp_a = dr/dp - dr/dv / dt and
    dr/dp_b = dr/dv / dt, with dr/dp, dr/dv SweptObstacleFactor's. */
class ChordObstacleFactor final : public ceres::SizedCostFunction<1, 2, 2>
{
public:
    /** \brief field must outlive the cost function; t in s; duration dt > 0 in s; eps >= 0 and sigma > 0 in m. */
    static ceres::CostFunction *create(const TimedEsdf *field, double t, double duration, double eps, double sigma);

    ChordObstacleFactor(const TimedEsdf *field, double t, double duration, double eps, double sigma);
    bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

private:
    SweptObstacleFactor swept_;
    double duration_;
};
}  // namespace stplan::optimization
