#pragma once

#include <ceres/sized_cost_function.h>

namespace stplan::optimization
{
/** \brief The speed limit per axis on the straight motion between two consecutive support states, the motion the
    output path actually prescribes and the motion validator checks: with u = (p_{i+1} - p_i) / dt,
    r_k = max(0, |u_k| - limit) / sigma, k = x, y. Parameter blocks: p_i, p_{i+1} (2 each); 2 residuals;
    dr_k/dp_{i+1,k} = sign(u_k) / (sigma dt) = -dr_k/dp_{i,k} while active.

    The GP prior only ties v_i to that motion softly, so a hinge on v_i alone can leave a chord slightly too fast. */
class SegmentSpeedFactor final : public ceres::SizedCostFunction<2, 2, 2>
{
public:
    /** \brief dt > 0 in s, limit > 0 in m/s, sigma > 0 in m/s. */
    static ceres::CostFunction *create(double dt, double limit, double sigma);

    SegmentSpeedFactor(double dt, double limit, double sigma);
    bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

private:
    double dt_;
    double limit_;
    double sigma_;
};
}  // namespace stplan::optimization
