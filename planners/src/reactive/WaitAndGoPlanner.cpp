#include "stplan/planners/reactive/WaitAndGoPlanner.h"

#include <algorithm>
#include <cmath>

#include "reactive/PolicyRollout.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace stplan::planners
{
using spaces::StateTimeSpace;

WaitAndGoPlanner::WaitAndGoPlanner(const ompl::base::SpaceInformationPtr &si) : PolicyPlanner(si, "WG")
{
    declareParam<double>("lookahead", this, &WaitAndGoPlanner::setLookahead, &WaitAndGoPlanner::getLookahead,
                         "0.1:0.1:30.0");
}

void WaitAndGoPlanner::setLookahead(double lookahead)
{
    if (!(lookahead > 0.0 && lookahead <= 30.0))
        throw world::Exception("WG: lookahead must be in (0, 30] s");
    lookahead_ = lookahead;
}

PolicyPlanner::Policy WaitAndGoPlanner::makePolicy(const PlanningQuery &query)
{
    const world::DynamicEnvironment &environment = *query.checker->getEnvironment();
    const double vMax = si_->getStateSpace()->as<StateTimeSpace>()->getVMax();
    const Eigen::Vector2d target = query.goal->getGoalPosition();
    const double lookahead = lookahead_;
    return
        [&environment, vMax, target, lookahead](const Eigen::Vector2d &p, double t, double duration) -> Eigen::Vector2d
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
}
}  // namespace stplan::planners
