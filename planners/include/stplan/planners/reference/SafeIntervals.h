#pragma once

#include <Eigen/Core>
#include <vector>

#include "stplan/world/MovingObstacles.h"

namespace stplan::planners
{
/** \brief A closed time interval [begin, end], s; end may be +inf. */
struct TimeInterval
{
    double begin{0.0};
    double end{0.0};

    bool contains(double t) const { return t >= begin && t <= end; }
};

/** \brief The safe intervals of the fixed point p over [timeBegin, timeEnd]: the maximal closed intervals of time in
    which every obstacle present keeps its radius from p (|p - o_i(t)| >= C_i), in time order (Phillips and
    Likhachev, SIPP, ICRA 2011).

    Exact for stplan's tracks: on each linear piece of a track the times at which the disc covers p are the open
    interval between the roots of a quadratic, so nothing is sampled. The last interval ends at +inf when p is safe
    from its begin to timeEnd (what happens after timeEnd is not looked at); an interval that ends before timeEnd
    ends at the time an obstacle reaches p. Empty when p is covered all through [timeBegin, timeEnd]. Requires
    timeEnd >= timeBegin. */
std::vector<TimeInterval> safeIntervals(const world::MovingObstacles &obstacles, const Eigen::Vector2d &p,
                                        double timeBegin, double timeEnd);
}  // namespace stplan::planners
