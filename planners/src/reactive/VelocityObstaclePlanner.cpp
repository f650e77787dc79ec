#include "stplan/planners/reactive/VelocityObstaclePlanner.h"

#include "reactive/PolicyRollout.h"
#include "reactive/VelocitySelection.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace stplan::planners
{
using spaces::StateTimeSpace;

VelocityObstaclePlanner::VelocityObstaclePlanner(const ompl::base::SpaceInformationPtr &si) : PolicyPlanner(si, "VO")
{
    declareParam<double>("time_horizon", this, &VelocityObstaclePlanner::setTimeHorizon,
                         &VelocityObstaclePlanner::getTimeHorizon, "0.1:0.1:10.0");
    declareParam<double>("safety_margin", this, &VelocityObstaclePlanner::setSafetyMargin,
                         &VelocityObstaclePlanner::getSafetyMargin, "0.0:0.01:1.0");
}

void VelocityObstaclePlanner::setTimeHorizon(double horizon)
{
    if (!(horizon >= 0.1 && horizon <= 10.0))
        throw world::Exception("VO: time_horizon must be in [0.1, 10] s");
    timeHorizon_ = horizon;
}

void VelocityObstaclePlanner::setSafetyMargin(double margin)
{
    if (!(margin >= 0.0 && margin <= 1.0))
        throw world::Exception("VO: safety_margin must be in [0, 1] m");
    safetyMargin_ = margin;
}

PolicyPlanner::Policy VelocityObstaclePlanner::makePolicy(const PlanningQuery &query)
{
    const world::DynamicEnvironment &environment = *query.checker->getEnvironment();
    detail::VelocitySelection::Options options;
    options.vMax = si_->getStateSpace()->as<StateTimeSpace>()->getVMax();
    options.timeHorizon = timeHorizon_;
    const Eigen::Vector2d target = query.goal->getGoalPosition();
    const double margin = safetyMargin_;
    return
        [&environment, options, target, margin](const Eigen::Vector2d &p, double t, double duration) -> Eigen::Vector2d
    {
        const Eigen::Vector2d preferred = detail::PolicyRollout::fastestToward(p, target, options.vMax, duration);
        return detail::VelocitySelection::selectAvoiding(environment, preferred, p, t, duration, margin, options);
    };
}
}  // namespace stplan::planners
