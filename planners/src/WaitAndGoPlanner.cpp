#include "stplan/planners/WaitAndGoPlanner.h"

#include <ompl/base/PlannerData.h>

#include <algorithm>
#include <cmath>

#include "PolicyQuery.h"
#include "PolicyRollout.h"
#include "stplan/ompl_ext/StateTimeGoalRegion.h"
#include "stplan/ompl_ext/StateTimeValidityChecker.h"
#include "stplan/spaces/Exception.h"
#include "stplan/spaces/StateTimeSpace.h"

namespace stplan::planners
{
using spaces::StateTimeSpace;

WaitAndGoPlanner::WaitAndGoPlanner(const ompl::base::SpaceInformationPtr &si) : ompl::base::Planner(si, "WG")
{
    if (!dynamic_cast<const StateTimeSpace *>(si->getStateSpace().get()))
        throw Exception("WG: the state space must be a stplan::spaces::StateTimeSpace");
    specs_.approximateSolutions = true;
    specs_.directed = true;
    declareParam<double>("control_period", this, &WaitAndGoPlanner::setControlPeriod,
                         &WaitAndGoPlanner::getControlPeriod, "0.01:0.01:1.0");
    declareParam<double>("lookahead", this, &WaitAndGoPlanner::setLookahead, &WaitAndGoPlanner::getLookahead,
                         "0.1:0.1:30.0");
}

void WaitAndGoPlanner::setControlPeriod(double period)
{
    if (!(period > 0.0 && period <= 1.0))
        throw Exception("WG: control_period must be in (0, 1] s");
    controlPeriod_ = period;
}

void WaitAndGoPlanner::setLookahead(double lookahead)
{
    if (!(lookahead > 0.0 && lookahead <= 30.0))
        throw Exception("WG: lookahead must be in (0, 30] s");
    lookahead_ = lookahead;
}

void WaitAndGoPlanner::clear()
{
    Planner::clear();
    lastPath_.reset();
    lastExact_ = false;
}

ompl::base::PlannerStatus WaitAndGoPlanner::solve(const ompl::base::PlannerTerminationCondition &ptc)
{
    checkValidity();
    const detail::PolicyQuery query = detail::readPolicyQuery(getName(), pdef_, si_, pis_);
    if (query.status != ompl::base::PlannerStatus::UNKNOWN)
        return query.status;
    const auto *goal = query.goal;
    const auto &checker = query.checker;
    const ompl::base::State *start = query.start;

    const auto &environment = *checker->getEnvironment();
    const double vMax = si_->getStateSpace()->as<StateTimeSpace>()->getVMax();
    const Eigen::Vector2d target = goal->getGoalPosition();
    const double lookahead = lookahead_;
    const auto policy = [&](const Eigen::Vector2d &p, double t, double duration) -> Eigen::Vector2d
    {
        const Eigen::Vector2d go = detail::PolicyRollout::fastestToward(p, target, vMax, duration);
        const double speed = go.cwiseAbs().maxCoeff();
        if (!(speed > 0.0))
            return go;
        // The straight motion to the goal, up to the look-ahead (or the goal, if nearer).
        const double toGoal = (target - p).cwiseAbs().maxCoeff() / speed;
        const double horizon = std::min(lookahead, toGoal);
        const Eigen::Vector2d end = p + go * horizon;
        const bool clear = environment.boundary().contains(end) &&
                           !std::isfinite(environment.staticObstacles().firstContactFraction(p, end)) &&
                           !std::isfinite(environment.obstacles().firstContactTime(p, t, end, t + horizon));
        return clear ? go : Eigen::Vector2d::Zero();
    };

    const double endTime = si_->getStateSpace()->as<StateTimeSpace>()->getTimeMax();
    const auto result = detail::PolicyRollout::run(si_, start, *goal, policy, controlPeriod_, endTime, ptc);
    lastPath_ = result.path;
    lastExact_ = result.exact;
    return detail::PolicyRollout::report(pdef_, result, getName());
}

void WaitAndGoPlanner::getPlannerData(ompl::base::PlannerData &data) const
{
    Planner::getPlannerData(data);
    if (!lastPath_)
        return;
    detail::PolicyRollout::Result result;
    result.path = lastPath_;
    result.exact = lastExact_;
    detail::PolicyRollout::addToPlannerData(result, data);
}
}  // namespace stplan::planners
