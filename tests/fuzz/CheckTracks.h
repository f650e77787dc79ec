#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdlib>

#include "stplan/ompl_ext/MovingObstacles.h"

namespace stplan::fuzz
{
/** \brief Uses every track the way the planners do (its linear pieces over its whole life, and positions at both
    ends and the middle of each piece) and aborts, which the fuzzer reports, when a velocity or position is not
    finite: whatever a reader accepts must be safe to plan in. */
inline void checkTracks(const ext::MovingObstacles &obstacles)
{
    for (const ext::ObstacleTrack &track : obstacles.tracks())
    {
        const double end = track.hasTail() ? track.times().back() + 1.0 : track.endTime();
        track.forEachMotion(track.beginTime(), end,
                            [&](const ext::LinearMotion &motion)
                            {
                                const double middle = 0.5 * (motion.timeBegin + motion.timeEnd);
                                Eigen::Vector2d p(0.0, 0.0);
                                if (!motion.velocity.allFinite() || !motion.at(motion.timeEnd).allFinite() ||
                                    !std::isfinite(middle) || (track.positionAt(middle, &p) && !p.allFinite()))
                                    std::abort();
                            });
    }
}
}  // namespace stplan::fuzz
