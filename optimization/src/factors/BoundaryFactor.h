#pragma once

#include <ceres/cost_function.h>

#include "stplan/world/WorkspaceBoundary.h"

namespace stplan::optimization
{
/** \brief The workspace boundary as one more distance term: r = max(0, eps - b(p)) / sigma with b the signed
    distance to the border (positive inside, WorkspaceBoundary::signedDistance). Parameter block: p (2); 1 residual;
    dr/dp = -grad b / sigma while active. Optionally a second, softer hinge (the boundary clearance,
    TrajectoryOptimizer::Options::boundaryClearance) on the same distance, evaluated once: then 2 residuals.

    Its margin eps is separate from (and much smaller than) the obstacles' one, because the paper's start and goal
    lie on the border itself (the middle-left and middle-right points): a large margin there would bend the first
    and last support states away from their fixed ends. */
class BoundaryFactor final : public ceres::CostFunction
{
public:
    /** \brief One hinge r = max(0, eps - b) / sigma: eps >= 0 and sigma > 0 in m. */
    struct Hinge
    {
        double eps;
        double sigma;
    };

    /** \brief The one hinge (eps, sigma). */
    static ceres::CostFunction *create(const world::WorkspaceBoundary &boundary, double eps, double sigma);
    /** \brief Two hinges on the same distance, residuals in this order. */
    static ceres::CostFunction *create(const world::WorkspaceBoundary &boundary, Hinge first, Hinge second);

    bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

private:
    BoundaryFactor(const world::WorkspaceBoundary &boundary, Hinge first, Hinge second, int hinges);

    world::WorkspaceBoundary boundary_;
    /** The hinges, in residual order; a one-hinge factor holds its hinge in both. */
    Hinge hinges_[2];
};
}  // namespace stplan::optimization
