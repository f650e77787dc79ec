#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace stplan::world
{
/** \brief Closed-form distance queries for two points in linear motion, written in relative coordinates: the
    offset between them is offset + rate * tau for tau in [0, duration]. These are the exact tests behind the motion
    validator (docs/DESIGN.md Section 3): the minimum of a clamped quadratic, and the first root of |d + w tau| = r.
    They are inline: every exact check calls them once per obstacle piece, in the validator's and the back end's
    innermost loops. */
namespace relative_motion
{
/** \brief The tau in [0, duration] minimising |offset + rate * tau|. */
inline double closestApproachTime(const Eigen::Vector2d &offset, const Eigen::Vector2d &rate, double duration)
{
    const double a = rate.squaredNorm();
    if (a <= 0.0 || duration <= 0.0)
        return 0.0;
    // d/dtau |offset + rate tau|^2 = 0  <=>  tau = -(offset . rate) / |rate|^2, clamped to the interval.
    return std::clamp(-offset.dot(rate) / a, 0.0, duration);
}

/** \brief min over tau in [0, duration] of |offset + rate * tau|. duration >= 0. */
inline double minimumDistance(const Eigen::Vector2d &offset, const Eigen::Vector2d &rate, double duration)
{
    return (offset + rate * closestApproachTime(offset, rate, duration)).norm();
}

/** \brief A lower bound of minimumDistance(offset, rate, duration) without a division or a root: the larger over
    the two axes of the least |offset_k + rate_k tau|, tau in [0, duration]. */
inline double axisSeparation(const Eigen::Vector2d &offset, const Eigen::Vector2d &rate, double duration)
{
    double separation = 0.0;
    for (int k = 0; k < 2; ++k)
    {
        const double begin = offset[k];
        const double end = offset[k] + rate[k] * duration;
        if ((begin > 0.0) == (end > 0.0) && begin != 0.0 && end != 0.0)
            separation = std::max(separation, std::min(std::abs(begin), std::abs(end)));
    }
    return separation;
}

/** \brief The smallest tau in [0, duration] with |offset + rate * tau| < radius, or +inf when there is none. */
inline double firstTimeWithin(const Eigen::Vector2d &offset, const Eigen::Vector2d &rate, double duration,
                              double radius)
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
}  // namespace relative_motion
}  // namespace stplan::world
