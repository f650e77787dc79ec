#pragma once

#include <Eigen/Core>

namespace stplan::ext
{
/** \brief Closed-form distance queries for two points in linear motion, written in relative coordinates: the
    offset between them is offset + rate * tau for tau in [0, duration]. These are the exact tests behind the motion
    validator (docs/DESIGN.md Section 3): the minimum of a clamped quadratic, and the first root of |d + w tau| = r. */
namespace relative_motion
{
/** \brief min over tau in [0, duration] of |offset + rate * tau|. duration >= 0. */
double minimumDistance(const Eigen::Vector2d &offset, const Eigen::Vector2d &rate, double duration);

/** \brief The tau in [0, duration] minimising |offset + rate * tau|. */
double closestApproachTime(const Eigen::Vector2d &offset, const Eigen::Vector2d &rate, double duration);

/** \brief The smallest tau in [0, duration] with |offset + rate * tau| < radius, or +inf when there is none. */
double firstTimeWithin(const Eigen::Vector2d &offset, const Eigen::Vector2d &rate, double duration, double radius);
}  // namespace relative_motion
}  // namespace stplan::ext
