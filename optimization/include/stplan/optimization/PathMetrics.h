#pragma once

#include <ompl/geometric/PathGeometric.h>

#include <Eigen/Core>
#include <limits>

namespace stplan::optimization
{
/** \brief Smoothness of a state-time path as the closed loop feels it: the path is sampled at t_k = t_0 + k
    timeStep up to min(endTime, its end time) (the last sample at that end), u_k is the velocity of the straight
    motion between samples k and k + 1, u_{-1} = startVelocity (the robot's velocity before the path starts), and
    the result is the mean over k of |(u_k - u_{k-1}) / timeStep|^2, in m^2/s^4. A path of one state, or one that
    ends at t_0, gives 0. timeStep in s, positive. */
double meanSquaredAcceleration(const ompl::geometric::PathGeometric &path, const Eigen::Vector2d &startVelocity,
                               double timeStep, double endTime = std::numeric_limits<double>::infinity());

/** \brief The time (s) of the first waypoint of a path that is not valid (SpaceInformation::isValid), or where the
    first motion starts that fails SpaceInformation::checkMotion (the exact motion validator); +inf when the whole
    path is valid. */
double firstInvalidTime(const ompl::geometric::PathGeometric &path);
}  // namespace stplan::optimization
