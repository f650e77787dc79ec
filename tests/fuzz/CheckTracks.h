#pragma once

#include <cstdlib>

#include "stplan/world/MovingObstacles.h"

namespace stplan::fuzz
{
/** \brief Uses every track the way the planners do (its linear pieces over its whole life, with their velocity and
    end position) and aborts, which the fuzzer reports, when one is not finite: whatever a reader accepts must be
    safe to plan in. Constant time per piece, so that a large accepted input does not time out here. */
inline void checkTracks(const world::MovingObstacles &obstacles)
{
    for (const world::ObstacleTrack &track : obstacles.tracks())
    {
        const double end = track.hasTail() ? track.times().back() + 1.0 : track.endTime();
        track.forEachMotion(track.beginTime(), end,
                            [](const world::LinearMotion &motion)
                            {
                                if (!motion.velocity.allFinite() || !motion.at(motion.timeEnd).allFinite())
                                    std::abort();
                            });
    }
}
}  // namespace stplan::fuzz
