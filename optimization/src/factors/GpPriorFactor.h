#pragma once

#include <ceres/sized_cost_function.h>

#include "stplan/optimization/GpPrior.h"

namespace stplan::optimization
{
/** \brief The GP prior between two consecutive support states (GpPrior): r = W (Phi(dt) xi_{i-1} - xi_i) with
    W^T W = Q(dt)^-1, so that 1/2 |r|^2 is the prior's cost. Parameter blocks: p_{i-1}, v_{i-1}, p_i, v_i (2 each);
    4 residuals. The residual is linear in the states, so its Jacobians are constant:
    dr/dp_{i-1} = W [I; 0], dr/dv_{i-1} = W [dt I; I], dr/dp_i = W [-I; 0], dr/dv_i = W [0; -I]. */
class GpPriorFactor final : public ceres::SizedCostFunction<4, 2, 2, 2, 2>
{
public:
    /** \brief dt in s, positive. The caller owns the returned cost function (or hands it to a ceres::Problem). */
    static ceres::CostFunction *create(const GpPrior &prior, double dt);

    GpPriorFactor(const GpPrior &prior, double dt);
    bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

private:
    double dt_;
    GpPrior::Matrix4 whitening_;
};
}  // namespace stplan::optimization
