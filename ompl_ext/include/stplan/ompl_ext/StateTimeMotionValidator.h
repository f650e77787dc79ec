#pragma once

#include <ompl/base/MotionValidator.h>

#include <atomic>
#include <cstddef>
#include <utility>

#include "stplan/world/DynamicEnvironment.h"

namespace stplan::ext
{
OMPL_CLASS_FORWARD(StateTimeMotionValidator);

/** \brief Exact validity of the straight state-time motion s1 -> s2 among moving obstacles.

    A motion is valid iff time moves forward (t2 > t1), the motion's velocity (p2 - p1) / (t2 - t1) respects vMax
    per axis, both end states are valid (so the whole segment stays in the convex workspace), and for every piece of
    linear obstacle motion overlapping [t1, t2] the closed-form minimum of |(p_r - o_i) + (v - v_i) tau| is at least
    the obstacle's radius, and the segment keeps clear of every static polygon (exact segment-polygon distance,
    StaticPolygon::minimumClearance). Nothing is sampled: this is the guard every reported path must pass
    (docs/DESIGN.md Section 3).

    The overload with lastValid gives the exact first time of contact (or of leaving the workspace); the reported
    state is backed off by 1e-9 of the motion so that it is itself valid.

    @par External documentation
    The forward-time and speed rules follow OMPL's SpaceTimeMotionValidator (demos/SpaceTimePlanning.cpp). */
class StateTimeMotionValidator : public ompl::base::MotionValidator
{
public:
    StateTimeMotionValidator(const ompl::base::SpaceInformationPtr &si, world::DynamicEnvironmentPtr environment);

    bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const override;
    bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                     std::pair<ompl::base::State *, double> &lastValid) const override;

    /** \brief The exact minimum clearance (m) to the obstacles (moving discs and static polygons) along s1 -> s2,
        ignoring the time and speed rules; +inf when no obstacle is present. */
    double minimumClearance(const ompl::base::State *s1, const ompl::base::State *s2) const;

    const world::DynamicEnvironmentPtr &getEnvironment() const { return environment_; }

private:
    /** Time and speed rules only. */
    bool isAdmissible(const ompl::base::State *s1, const ompl::base::State *s2) const;
    /** The moving discs' part of the check, with the blocker hint. */
    bool isMotionClear(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1, double t1) const;

    world::DynamicEnvironmentPtr environment_;
    /** The obstacle that blocked the last invalid motion, looked at first next time (MovingObstacles::isMotionClear
        with a hint): planners try many motions from one state, and one pedestrian tends to block most of them. A
        hint only, so relaxed atomic access suffices when one validator serves several threads. */
    mutable std::atomic<std::size_t> blockerHint_{0};
};
}  // namespace stplan::ext
