#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

#include "stplan/world/LinearMotion.h"

namespace stplan::world
{
/** \brief The motion of one disc-shaped obstacle: timestamped positions, linear in between, and optionally a tail
    velocity that extrapolates the last sample forever (this is how a constant-velocity prediction is stored).

    The obstacle is present from its first sample to its last (or forever, with a tail) and absent outside that life.
    Two samples with the same time are a jump: the obstacle is at the first position just before and at the second
    position from then on (the simulation's re-entry at the antipodal point). The radius is the centre-to-centre
    safe distance C_s between the point robot and this obstacle: they collide iff |p - o(t)| < radius. */
class ObstacleTrack
{
public:
    /** \brief A track with no samples yet. radius in m, must be positive. */
    ObstacleTrack(int id, double radius);

    int id() const { return id_; }
    double radius() const { return radius_; }
    /** \brief Sets the safe distance, m; must be positive. */
    void setRadius(double radius);

    /** \brief Appends a sample. Times must not decrease; an equal time is a jump. Throws stplan::world::Exception on a
        non-finite value, a decreasing time, or a step from the previous sample whose velocity (or difference of
        positions) is not a finite double. */
    void addSample(double time, const Eigen::Vector2d &position);
    /** \brief Extrapolates the last sample forever at this velocity (m/s). */
    void setTailVelocity(const Eigen::Vector2d &velocity);
    bool hasTail() const { return hasTail_; }
    const Eigen::Vector2d &tailVelocity() const { return tailVelocity_; }

    bool empty() const { return times_.empty(); }
    std::size_t sampleCount() const { return times_.size(); }
    const std::vector<double> &times() const { return times_; }
    const std::vector<Eigen::Vector2d> &positions() const { return positions_; }

    /** \brief Time of the first sample, s (+inf for an empty track). */
    double beginTime() const { return times_.empty() ? std::numeric_limits<double>::infinity() : times_.front(); }
    /** \brief Time of the last sample, or +inf with a tail (-inf for an empty track). */
    double endTime() const
    {
        if (times_.empty())
            return -std::numeric_limits<double>::infinity();
        return hasTail_ ? std::numeric_limits<double>::infinity() : times_.back();
    }
    bool isPresent(double t) const { return t >= beginTime() && t <= endTime(); }

    /** \brief The position at time t (after a jump at t, the new position); false when absent at t. */
    bool positionAt(double t, Eigen::Vector2d *position) const;

    /** \brief True when the track jumps (two samples with the same time and different positions) at a time in
        (timeBegin, timeEnd]. */
    bool jumpsWithin(double timeBegin, double timeEnd) const;

    /** \brief Calls visit(const LinearMotion &) for every linear piece of the track that overlaps [timeBegin,
        timeEnd], clipped to it, in time order. Jumps produce no piece of their own; a single sample without a tail
        produces an instant. */
    template <class Visitor>
    void forEachMotion(double timeBegin, double timeEnd, Visitor &&visit) const;

private:
    int id_;
    double radius_;
    std::vector<double> times_;
    std::vector<Eigen::Vector2d> positions_;
    bool hasTail_{false};
    Eigen::Vector2d tailVelocity_{0.0, 0.0};
};

template <class Visitor>
void ObstacleTrack::forEachMotion(double timeBegin, double timeEnd, Visitor &&visit) const
{
    if (times_.empty() || timeEnd < timeBegin || timeEnd < times_.front() || timeBegin > endTime())
        return;
    const std::size_t n = times_.size();
    if (n == 1 && hasTail_)
    {
        // A constant-velocity prediction: one piece from its sample on.
        const double a = std::max(times_[0], timeBegin);
        visit(LinearMotion{a, timeEnd, positions_[0] + tailVelocity_ * (a - times_[0]), tailVelocity_});
        return;
    }
    // First sample index i whose piece [t_i, t_{i+1}] can overlap: the last i with t_i <= timeBegin.
    std::size_t i =
        static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), timeBegin) - times_.begin());
    i = i == 0 ? 0 : i - 1;
    if (n == 1 && !hasTail_)
    {
        visit(LinearMotion{times_[0], times_[0], positions_[0], Eigen::Vector2d::Zero()});
        return;
    }
    for (; i + 1 < n && times_[i] <= timeEnd; ++i)
    {
        const double t0 = times_[i];
        const double t1 = times_[i + 1];
        if (t1 <= t0 || t1 < timeBegin)
            continue;  // a jump, or a piece that ends before the window
        const Eigen::Vector2d velocity = (positions_[i + 1] - positions_[i]) / (t1 - t0);
        const double a = std::max(t0, timeBegin);
        const double b = std::min(t1, timeEnd);
        visit(LinearMotion{a, b, positions_[i] + velocity * (a - t0), velocity});
    }
    if (hasTail_ && times_.back() <= timeEnd)
    {
        const double a = std::max(times_.back(), timeBegin);
        visit(LinearMotion{a, timeEnd, positions_.back() + tailVelocity_ * (a - times_.back()), tailVelocity_});
    }
}
}  // namespace stplan::world
