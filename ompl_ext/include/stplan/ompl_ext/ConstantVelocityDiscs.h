#pragma once

#include <Eigen/Core>
#include <vector>

#include "stplan/ompl_ext/MovingObstacles.h"

namespace stplan::ext
{
/** \brief The obstacles of a MovingObstacles that move at constant velocity from a single sample on (a
    constant-velocity prediction stores every obstacle this way), in flat arrays for the motion validator's
    question, and the other tracks as they are.

    isMotionClear() answers exactly what MovingObstacles::isMotionClear() answers for the same obstacles, by the
    same arithmetic (tests compare them on random motions); it only skips the per-track bookkeeping. */
class ConstantVelocityDiscs
{
public:
    ConstantVelocityDiscs() = default;
    explicit ConstantVelocityDiscs(const MovingObstacles &obstacles);

    /** \brief Whether the straight robot motion from (p0, t0) to (p1, t1) keeps at least every obstacle's radius
        from its centre throughout (MovingObstacles::isMotionClear). */
    bool isMotionClear(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1, double t1) const;

    /** \brief How many obstacles are in the flat arrays; the rest are checked track by track. */
    std::size_t flatCount() const { return radius_.size(); }

private:
    /** Per flat obstacle: the time of its sample (s), its position then (m), its velocity (m/s), its radius (m). */
    std::vector<double> time_;
    std::vector<double> x_;
    std::vector<double> y_;
    std::vector<double> vx_;
    std::vector<double> vy_;
    std::vector<double> radius_;
    MovingObstacles others_;
};
}  // namespace stplan::ext
