#pragma once

#include "stplan/planners/reactive/PolicyPlanner.h"

namespace stplan::planners
{
OMPL_CLASS_FORWARD(WaitAndGoPlanner);

/** \brief Wait-and-go, registered as `WG`: the paper's simplest reactive baseline. Every control period the robot
    heads straight for the goal at the fastest admissible speed (vMax on the longer axis), unless that straight
    motion is predicted to hit an obstacle (or leave the workspace) within the look-ahead time, in which case it
    stops (zero velocity) for the period and looks again.

    The planner produces its state-time path by rolling that policy forward against the predicted obstacles (the
    validity checker's environment) at the control period, until the goal is reached or the space's time window
    [t0, t0 + horizon] ends (PolicyPlanner). Every segment is checked with the exact motion validator; the first
    rejected one (an obstacle running into the waiting robot, say) ends the path there. A path that reaches the goal
    is an exact solution; any other, even the start state alone (the policy's answer is then to stay), is
    approximate.

    Parameters (declareParam):
    - `control_period` (s, (0, 1]): the period of the policy (PolicyPlanner). Shorter reacts sooner and gives more
      waypoints.
    - `lookahead` (s, (0, 30]): how far ahead the straight motion must be clear to go. Longer waits more often (it
      waits for anything that will cross the line, however late); shorter goes more and is hit more when it does
      stop in an obstacle's way.

    Requires a StateTimeSpace, a StateTimeValidityChecker and a StateTimeGoalRegion.

    @par External documentation
    docs/DESIGN.md Section 6; the "wait-and-go" baseline of D. Zhu et al., "Online State-Time Trajectory Planning Using
    Timed-ESDF in Highly Dynamic Environments" (the paper stplan implements). */
class WaitAndGoPlanner : public PolicyPlanner
{
public:
    explicit WaitAndGoPlanner(const ompl::base::SpaceInformationPtr &si);
    ~WaitAndGoPlanner() override = default;

    /** \brief How long the straight motion must be clear to go, s; in (0, 30]. */
    void setLookahead(double lookahead);
    double getLookahead() const { return lookahead_; }

protected:
    /** \brief Straight for the query's goal at full speed while that motion is clear for the look-ahead, else stop. */
    Policy makePolicy(const PlanningQuery &query) override;

private:
    double lookahead_{1.0};
};
}  // namespace stplan::planners
