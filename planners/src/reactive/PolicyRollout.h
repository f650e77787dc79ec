#pragma once

#include <ompl/base/Planner.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>

#include <Eigen/Core>
#include <memory>
#include <string>

#include "stplan/ompl_ext/StateTimeGoalRegion.h"
#include "stplan/planners/reactive/PolicyPlanner.h"

namespace stplan::planners::detail
{
/** \brief Rolls a reactive policy forward in time to turn it into a state-time path, as the reactive baselines
    (WG, VO, and DC's channel follower) do: every control period the policy chooses a velocity, the robot moves
    at it for one period, and each segment is checked with the exact motion validator (si->checkMotion). The first
    rejected segment ends the roll-out and is left out, so every segment of the result is valid.

    The state-time convention of the space is kept: each state carries the velocity of the motion that leaves it
    (the last one, of the motion that arrives), and the start keeps its own velocity when no motion leaves it. */
class PolicyRollout
{
public:
    /** \brief The velocity (m/s) to drive during [time, time + duration] from position, chosen by the policy. */
    using Policy = PolicyPlanner::Policy;

    struct Result
    {
        /** The rolled-out path, at least the start state. */
        std::shared_ptr<ompl::geometric::PathGeometric> path;
        /** True when the last state satisfies the goal. */
        bool exact{false};
        /** True when a segment was rejected by the motion validator (the path stops before it). */
        bool truncated{false};
        /** Distance (m) from the last state to the goal position. */
        double distanceToGoal{0.0};
    };

    /** \brief Rolls out from start until the goal is satisfied, endTime (s) is reached, a segment is rejected or
        ptc fires. controlPeriod (s) must be positive; velocities are clamped to +-vMax per axis. */
    static Result run(const ompl::base::SpaceInformationPtr &si, const ompl::base::State *start,
                      const ext::StateTimeGoalRegion &goal, const Policy &policy, double controlPeriod, double endTime,
                      const ompl::base::PlannerTerminationCondition &ptc);

    /** \brief Adds the roll-out to the problem definition (an exact solution when it reaches the goal, an
        approximate one otherwise, even if it is only the start state: the policy's answer is then to stay) and
        returns the matching status. */
    static ompl::base::PlannerStatus report(const ompl::base::ProblemDefinitionPtr &pdef, const Result &result,
                                            const std::string &plannerName);

    /** \brief Adds a rolled-out path's states as a chain of vertices and edges (start vertex first, the last one a
        goal vertex when exact). */
    static void addToPlannerData(const ompl::geometric::PathGeometric &path, bool exact, ompl::base::PlannerData &data);

    /** \brief The fastest velocity (m/s) straight from position to target under the per-axis limit vMax, slowed so
        that the robot does not overshoot the target within duration (s). Zero at the target. */
    static Eigen::Vector2d fastestToward(const Eigen::Vector2d &position, const Eigen::Vector2d &target, double vMax,
                                         double duration);
};
}  // namespace stplan::planners::detail
