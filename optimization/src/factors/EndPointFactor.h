#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

namespace stplan::optimization
{
/** \brief Holds the last support state softly at a target position (the front end's end point of a partial
    solution): r = (p - target) / sigma. Parameter block: p (2); 2 residuals; dr/dp = I / sigma. sigma (m) is how
    far the end may move for a cost of 1/2. */
class EndPointFactor final : public ceres::SizedCostFunction<2, 2>
{
public:
    /** \brief target in m, sigma > 0 in m. */
    static ceres::CostFunction *create(const Eigen::Vector2d &target, double sigma);

    EndPointFactor(const Eigen::Vector2d &target, double sigma);
    bool Evaluate(double const *const *parameters, double *residuals, double **jacobians) const override;

private:
    Eigen::Vector2d target_;
    double sigma_;
};
}  // namespace stplan::optimization
