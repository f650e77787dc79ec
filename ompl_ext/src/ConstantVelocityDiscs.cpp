#include "stplan/ompl_ext/ConstantVelocityDiscs.h"

#include <algorithm>

#include "stplan/ompl_ext/RelativeMotion.h"

namespace stplan::ext
{
ConstantVelocityDiscs::ConstantVelocityDiscs(const MovingObstacles &obstacles)
{
    for (const auto &track : obstacles.tracks())
    {
        if (track.sampleCount() != 1 || !track.hasTail())
        {
            others_.add(track);
            continue;
        }
        time_.push_back(track.times()[0]);
        x_.push_back(track.positions()[0].x());
        y_.push_back(track.positions()[0].y());
        vx_.push_back(track.tailVelocity().x());
        vy_.push_back(track.tailVelocity().y());
        radius_.push_back(track.radius());
    }
}

bool ConstantVelocityDiscs::isMotionClear(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1,
                                          double t1) const
{
    if (!others_.empty() && !others_.isMotionClear(p0, t0, p1, t1))
        return false;
    if (t1 < t0)
        return true;  // no motion overlaps (ObstacleTrack::forEachMotion)
    // The arithmetic of MovingObstacles::isMotionClear, ObstacleTrack::forEachMotion's single-piece case and the
    // axis-separation broad phase, obstacle by obstacle.
    const double duration = t1 - t0;
    const Eigen::Vector2d robotVelocity =
        duration > 0.0 ? Eigen::Vector2d((p1 - p0) / duration) : Eigen::Vector2d::Zero();
    const std::size_t n = radius_.size();
    for (std::size_t j = 0; j < n; ++j)
    {
        if (t1 < time_[j])
            continue;  // it appears after the motion
        const double begin = std::max(time_[j], t0);
        const Eigen::Vector2d velocity(vx_[j], vy_[j]);
        const Eigen::Vector2d position = Eigen::Vector2d(x_[j], y_[j]) + velocity * (begin - time_[j]);
        const Eigen::Vector2d robot = p0 + robotVelocity * (begin - t0);
        const Eigen::Vector2d offset = robot - position;
        const Eigen::Vector2d rate = robotVelocity - velocity;
        const double span = t1 - begin;
        if (relative_motion::axisSeparation(offset, rate, span) > radius_[j] + 1e-9)
            continue;
        if (!(relative_motion::minimumDistance(offset, rate, span) - radius_[j] >= 0.0))
            return false;
    }
    return true;
}
}  // namespace stplan::ext
