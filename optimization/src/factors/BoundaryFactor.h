#pragma once

#include <ceres/sized_cost_function.h>

#include "stplan/ompl_ext/WorkspaceBoundary.h"

namespace stplan::optimization
{
/** \brief The workspace boundary as one more distance term: r = max(0, eps - b(p)) / sigma with b the signed
    distance to the border (positive inside, WorkspaceBoundary::signedDistance). Parameter block: p (2); 1 residual;
    dr/dp = -grad b / sigma while active.

    Its margin eps is separate from (and much smaller than) the obstacles' one, because the paper's start and goal
    lie on the border itself (the middle-left and middle-right points): a large margin there would bend the first
    and last support states away from their fixed ends. */
class BoundaryFactor final : public ceres::SizedCostFunction<1, 2>
{
public:
    /** \brief eps >= 0 and sigma > 0 in m. */
    static ceres::CostFunction *create(const ext::WorkspaceBoundary &boundary, double eps, double sigma);

    BoundaryFactor(const ext::WorkspaceBoundary &boundary, double eps, double sigma);
    bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

private:
    ext::WorkspaceBoundary boundary_;
    double eps_;
    double sigma_;
};
}  // namespace stplan::optimization
