#pragma once

#include <ompl/base/goals/GoalSampleableRegion.h>

#include <Eigen/Core>

namespace stplan::ext
{
OMPL_CLASS_FORWARD(StateTimeGoalRegion);

/** \brief The goal of a state-time query: being within a threshold (m) of a goal position, at any time. The
    distance to the goal is the spatial distance only. It is sampleable, for bidirectional planners: a sample is
    the goal position at rest, at a time drawn uniformly from the space's time window no earlier than the earliest
    time at which the goal can be reached from the start at vMax per axis; samples that are not valid (an obstacle
    on the goal at that time) are redrawn a few times. */
class StateTimeGoalRegion : public ompl::base::GoalSampleableRegion
{
public:
    /** \brief goal in m; threshold in m (non-negative). */
    StateTimeGoalRegion(const ompl::base::SpaceInformationPtr &si, const Eigen::Vector2d &goal, double threshold);

    double distanceGoal(const ompl::base::State *state) const override;
    void sampleGoal(ompl::base::State *state) const override;
    /** \brief How many goal states a planner may draw (getMaxSampleCount()). Finite on purpose: BIT* and FMT* add
        goal samples while PlannerInputStates::haveMoreGoalStates(), which never ends for an unbounded count. */
    unsigned int maxSampleCount() const override;
    /** \brief Sets the number of goal samples a planner may draw; at least 1 (default 50). */
    void setMaxSampleCount(unsigned int count);
    unsigned int getMaxSampleCount() const { return maxSampleCount_; }

    const Eigen::Vector2d &getGoalPosition() const { return goal_; }
    /** \brief Earliest time, s, from which samples are drawn (the start time plus the shortest travel time). */
    void setEarliestTime(double t) { earliestTime_ = t; }
    double getEarliestTime() const { return earliestTime_; }

private:
    Eigen::Vector2d goal_;
    double earliestTime_;
    unsigned int maxSampleCount_{50};
    mutable ompl::RNG rng_;
};
}  // namespace stplan::ext
