#pragma once

#include <ceres/sized_cost_function.h>

namespace stplan::optimization
{
/** \brief The speed limit per axis on a support state's velocity as a hinge: r_k = max(0, |v_k| - limit) / sigma,
    k = x, y. Parameter block: v (2); 2 residuals; dr_k/dv_k = sign(v_k) / sigma while active.

    limit (m/s) is set a little below the robot's vMax so that the soft hinge's small residual violation at the
    optimum stays inside the hard limit the motion validator enforces; sigma (m/s) sets how soft it is. */
class VelocityLimitFactor final : public ceres::SizedCostFunction<2, 2>
{
public:
    /** \brief limit > 0 in m/s, sigma > 0 in m/s. */
    static ceres::CostFunction *create(double limit, double sigma);

    VelocityLimitFactor(double limit, double sigma);
    bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

private:
    double limit_;
    double sigma_;
};
}  // namespace stplan::optimization
