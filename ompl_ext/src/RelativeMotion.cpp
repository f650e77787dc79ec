#include "stplan/ompl_ext/RelativeMotion.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stplan::ext::relative_motion
{
double closestApproachTime(const Eigen::Vector2d &offset, const Eigen::Vector2d &rate, double duration)
{
    const double a = rate.squaredNorm();
    if (a <= 0.0 || duration <= 0.0)
        return 0.0;
    // d/dtau |offset + rate tau|^2 = 0  <=>  tau = -(offset . rate) / |rate|^2, clamped to the interval.
    return std::clamp(-offset.dot(rate) / a, 0.0, duration);
}

double minimumDistance(const Eigen::Vector2d &offset, const Eigen::Vector2d &rate, double duration)
{
    return (offset + rate * closestApproachTime(offset, rate, duration)).norm();
}

double firstTimeWithin(const Eigen::Vector2d &offset, const Eigen::Vector2d &rate, double duration, double radius)
{
    const double infinity = std::numeric_limits<double>::infinity();
    const double c = offset.squaredNorm() - radius * radius;
    if (c < 0.0)
        return 0.0;
    // Roots of |rate|^2 tau^2 + 2 (offset . rate) tau + c = 0; the distance falls below radius only while
    // approaching (b < 0) and only when the discriminant is positive (touching is not a collision).
    const double a = rate.squaredNorm();
    const double b = offset.dot(rate);
    if (a <= 0.0 || b >= 0.0)
        return infinity;
    const double discriminant = b * b - a * c;
    if (discriminant <= 0.0)
        return infinity;
    // The smaller root, in the cancellation-free form c / (-b + sqrt(disc)).
    const double tau = c / (-b + std::sqrt(discriminant));
    return tau <= duration ? tau : infinity;
}
}  // namespace stplan::ext::relative_motion
