#include "stplan/world/ObstacleTrack.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "stplan/world/Exception.h"

namespace stplan::world
{
ObstacleTrack::ObstacleTrack(int id, double radius) : id_(id), radius_(0.0)
{
    setRadius(radius);
}

void ObstacleTrack::setRadius(double radius)
{
    if (!std::isfinite(radius) || radius <= 0.0)
        throw Exception("ObstacleTrack " + std::to_string(id_) + ": radius must be positive and finite");
    radius_ = radius;
}

void ObstacleTrack::addSample(double time, const Eigen::Vector2d &position)
{
    if (!std::isfinite(time) || !position.allFinite())
        throw Exception("ObstacleTrack " + std::to_string(id_) + ": sample with a non-finite value");
    if (!times_.empty() && time < times_.back())
        throw Exception("ObstacleTrack " + std::to_string(id_) + ": sample times must not decrease");
    // The velocity towards this sample (forEachMotion) and every interpolated position (positionAt) must be finite.
    if (!times_.empty() && time > times_.back() &&
        !((position - positions_.back()) / (time - times_.back())).allFinite())
        throw Exception("ObstacleTrack " + std::to_string(id_) +
                        ": the motion to this sample overflows (a step too long for the time it takes)");
    times_.push_back(time);
    positions_.push_back(position);
}

void ObstacleTrack::setTailVelocity(const Eigen::Vector2d &velocity)
{
    if (!velocity.allFinite())
        throw Exception("ObstacleTrack " + std::to_string(id_) + ": non-finite tail velocity");
    hasTail_ = true;
    tailVelocity_ = velocity;
}

bool ObstacleTrack::positionAt(double t, Eigen::Vector2d *position) const
{
    if (times_.size() == 1 && hasTail_)
    {
        // A constant-velocity prediction (the common case, in the front end's innermost loops): the branch below
        // without the search.
        if (!(t >= times_[0]))
            return false;
        *position = positions_[0];
        *position += tailVelocity_ * (t - times_[0]);
        return true;
    }
    if (!isPresent(t))
        return false;
    // Last sample with time <= t: after a jump at t this is the new position.
    const auto upper = std::upper_bound(times_.begin(), times_.end(), t);
    const std::size_t i = static_cast<std::size_t>(upper - times_.begin()) - 1;
    if (i + 1 >= times_.size())
    {
        *position = positions_.back();
        if (hasTail_)
            *position += tailVelocity_ * (t - times_.back());
    }
    else
    {
        const double s = (t - times_[i]) / (times_[i + 1] - times_[i]);
        *position = positions_[i] + s * (positions_[i + 1] - positions_[i]);
    }
    return true;
}

bool ObstacleTrack::jumpsWithin(double timeBegin, double timeEnd) const
{
    // Samples i, i + 1 with times_[i] == times_[i + 1] in (timeBegin, timeEnd].
    auto i = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), timeBegin) - times_.begin());
    for (; i + 1 < times_.size() && times_[i] <= timeEnd; ++i)
        if (times_[i + 1] == times_[i] && positions_[i + 1] != positions_[i])
            return true;
    return false;
}
}  // namespace stplan::world
