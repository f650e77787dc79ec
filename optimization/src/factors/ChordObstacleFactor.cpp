#include "factors/ChordObstacleFactor.h"

#include <cassert>

namespace stplan::optimization
{
ceres::CostFunction *ChordObstacleFactor::create(const TimedEsdf *field, double t, double duration, double eps,
                                                 double sigma)
{
    return new ChordObstacleFactor(field, t, duration, eps, sigma);
}

ChordObstacleFactor::ChordObstacleFactor(const TimedEsdf *field, double t, double duration, double eps, double sigma)
    : swept_(field, t, duration, eps, sigma), duration_(duration)
{
    assert(duration_ > 0.0);
}

bool ChordObstacleFactor::Evaluate(double const *const *parameters, double *residuals, double **jacobians) const
{
    const Eigen::Map<const Eigen::Vector2d> a(parameters[0]);
    const Eigen::Map<const Eigen::Vector2d> b(parameters[1]);
    const Eigen::Vector2d v = (b - a) / duration_;
    const double *swept[] = {a.data(), v.data()};
    if (jacobians == nullptr)
        return swept_.Evaluate(swept, residuals, nullptr);
    double byPosition[2];
    double byVelocity[2];
    double *sweptJacobians[] = {byPosition, byVelocity};
    if (!swept_.Evaluate(swept, residuals, sweptJacobians))
        return false;
    for (int k = 0; k < 2; ++k)
    {
        if (jacobians[0] != nullptr)
            jacobians[0][k] = byPosition[k] - byVelocity[k] / duration_;
        if (jacobians[1] != nullptr)
            jacobians[1][k] = byVelocity[k] / duration_;
    }
    return true;
}
}  // namespace stplan::optimization
