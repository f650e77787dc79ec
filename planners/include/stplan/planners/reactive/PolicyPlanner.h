#pragma once

#include <ompl/base/Planner.h>
#include <ompl/geometric/PathGeometric.h>

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>

#include "stplan/ompl_ext/SelfValidatingPlanner.h"
#include "stplan/planners/PlanningQuery.h"

namespace stplan::planners
{
OMPL_CLASS_FORWARD(PolicyPlanner);

/** \brief The base of the reactive planners (WG, VO, DC): a planner that is a velocity policy and nothing else.

    A subclass implements makePolicy(): given the query, it returns the policy, the velocity to drive for one
    control period from a position at a time. The base does the rest, the same for every policy planner: solve()
    reads the query (PlanningQuery), asks for the policy, and rolls it forward against the predicted obstacles (the
    validity checker's environment) every control period, from the start until the goal is reached or the space's
    time window [t0, t0 + horizon] ends. Every segment is checked with the exact motion validator; the first
    rejected one ends the path there. A path that reaches the goal is an exact solution; any other, even the start
    state alone (the policy's answer is then to stay), is approximate. getPlannerData() gives the roll-out as a
    chain of vertices.

    Parameters (declareParam), declared first, before the subclass's own:
    - `control_period` (s, [0.01, 1], as declared): the period of the policy and of the path's waypoints. Shorter
      reacts sooner and gives more waypoints (one per period up to the time window's end, so at most 100 per s).

    Requires a stplan::spaces::StateTimeSpace (the constructor throws otherwise), a
    stplan::ext::StateTimeValidityChecker (solve() returns CRASH otherwise) and a stplan::ext::StateTimeGoalRegion
    (UNRECOGNIZED_GOAL_TYPE). Each solve() takes the next input start state (INVALID_START when there is none).

    @par External documentation
    docs/DESIGN.md Section 6 (the baselines); OMPL's guide to new planners, doc/markdown/newPlanner.md. */
class PolicyPlanner : public ompl::base::Planner, public ext::SelfValidatingPlanner
{
public:
    /** \brief The velocity (m/s) to drive during [time, time + duration] (s) from position (m). The roll-out sets
        a non-finite answer to zero and clamps the rest to +-vMax per axis. */
    using Policy = std::function<Eigen::Vector2d(const Eigen::Vector2d &position, double time, double duration)>;

    ~PolicyPlanner() override = default;

    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
    void getPlannerData(ompl::base::PlannerData &data) const override;
    void clear() override;

    /** \brief Period of the policy, s; in (0, 1]. */
    void setControlPeriod(double period);
    double getControlPeriod() const { return controlPeriod_; }

    /** \brief The last solve's roll-out, at least its start state (null before the first solve and after clear()).
        The solution added to the problem definition is a copy of it. */
    const ompl::geometric::PathGeometric *getLastRollout() const { return lastPath_.get(); }

protected:
    /** \brief name is the registered name, the prefix of every message. Throws stplan::world::Exception unless si's
       space is a stplan::spaces::StateTimeSpace. Declares `control_period` and the specs (approximate solutions,
        directed). */
    PolicyPlanner(const ompl::base::SpaceInformationPtr &si, const std::string &name);

    /** \brief The policy for this query. Called once per solve(), after the query has been read completely; the
        policy is used during that solve() only, so it may refer to the query's goal and checker. */
    virtual Policy makePolicy(const PlanningQuery &query) = 0;

private:
    double controlPeriod_{0.1};
    /** The last roll-out, for getPlannerData. */
    std::shared_ptr<ompl::geometric::PathGeometric> lastPath_;
    bool lastExact_{false};
};
}  // namespace stplan::planners
