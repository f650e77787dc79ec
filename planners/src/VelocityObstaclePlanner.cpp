#include "stplan/planners/VelocityObstaclePlanner.h"

#include <ompl/base/PlannerData.h>

#include "PolicyQuery.h"
#include "PolicyRollout.h"
#include "VelocitySelection.h"
#include "stplan/ompl_ext/StateTimeGoalRegion.h"
#include "stplan/ompl_ext/StateTimeValidityChecker.h"
#include "stplan/spaces/Exception.h"
#include "stplan/spaces/StateTimeSpace.h"

namespace stplan::planners
{
using spaces::StateTimeSpace;

VelocityObstaclePlanner::VelocityObstaclePlanner(const ompl::base::SpaceInformationPtr &si)
    : ompl::base::Planner(si, "VO")
{
    if (!dynamic_cast<const StateTimeSpace *>(si->getStateSpace().get()))
        throw Exception("VO: the state space must be a stplan::spaces::StateTimeSpace");
    specs_.approximateSolutions = true;
    specs_.directed = true;
    declareParam<double>("control_period", this, &VelocityObstaclePlanner::setControlPeriod,
                         &VelocityObstaclePlanner::getControlPeriod, "0.01:0.01:1.0");
    declareParam<double>("time_horizon", this, &VelocityObstaclePlanner::setTimeHorizon,
                         &VelocityObstaclePlanner::getTimeHorizon, "0.1:0.1:10.0");
    declareParam<double>("safety_margin", this, &VelocityObstaclePlanner::setSafetyMargin,
                         &VelocityObstaclePlanner::getSafetyMargin, "0.0:0.01:1.0");
}

void VelocityObstaclePlanner::setControlPeriod(double period)
{
    if (!(period > 0.0 && period <= 1.0))
        throw Exception("VO: control_period must be in (0, 1] s");
    controlPeriod_ = period;
}

void VelocityObstaclePlanner::setTimeHorizon(double horizon)
{
    if (!(horizon >= 0.1 && horizon <= 10.0))
        throw Exception("VO: time_horizon must be in [0.1, 10] s");
    timeHorizon_ = horizon;
}

void VelocityObstaclePlanner::setSafetyMargin(double margin)
{
    if (!(margin >= 0.0 && margin <= 1.0))
        throw Exception("VO: safety_margin must be in [0, 1] m");
    safetyMargin_ = margin;
}

void VelocityObstaclePlanner::clear()
{
    Planner::clear();
    lastPath_.reset();
    lastExact_ = false;
}

ompl::base::PlannerStatus VelocityObstaclePlanner::solve(const ompl::base::PlannerTerminationCondition &ptc)
{
    checkValidity();
    const detail::PolicyQuery query = detail::readPolicyQuery(getName(), pdef_, si_, pis_);
    if (query.status != ompl::base::PlannerStatus::UNKNOWN)
        return query.status;
    const auto *goal = query.goal;
    const auto &checker = query.checker;
    const ompl::base::State *start = query.start;

    const auto &environment = *checker->getEnvironment();
    detail::VelocitySelection::Options options;
    options.vMax = si_->getStateSpace()->as<StateTimeSpace>()->getVMax();
    options.timeHorizon = timeHorizon_;
    const Eigen::Vector2d target = goal->getGoalPosition();
    const double margin = safetyMargin_;
    const auto policy = [&](const Eigen::Vector2d &p, double t, double duration) -> Eigen::Vector2d
    {
        const Eigen::Vector2d preferred = detail::PolicyRollout::fastestToward(p, target, options.vMax, duration);
        detail::VelocitySelection::Options step = options;
        step.stepDuration = duration;
        const auto obstacles =
            detail::VelocitySelection::collect(environment.obstacles(), p, t, margin, duration, step);
        bool admissible = false;
        return detail::VelocitySelection::select(obstacles, preferred, environment.boundary(),
                                                 environment.staticObstacles(), p, step, &admissible);
    };

    const double endTime = si_->getStateSpace()->as<StateTimeSpace>()->getTimeMax();
    const auto result = detail::PolicyRollout::run(si_, start, *goal, policy, controlPeriod_, endTime, ptc);
    lastPath_ = result.path;
    lastExact_ = result.exact;
    return detail::PolicyRollout::report(pdef_, result, getName());
}

void VelocityObstaclePlanner::getPlannerData(ompl::base::PlannerData &data) const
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
