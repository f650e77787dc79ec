#include "stplan/planners/reactive/PolicyPlanner.h"

#include <ompl/base/PlannerData.h>

#include "reactive/PolicyRollout.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace stplan::planners
{
using spaces::StateTimeSpace;

PolicyPlanner::PolicyPlanner(const ompl::base::SpaceInformationPtr &si, const std::string &name)
    : ompl::base::Planner(si, name)
{
    if (!dynamic_cast<const StateTimeSpace *>(si->getStateSpace().get()))
        throw world::Exception(name + ": the state space must be a stplan::spaces::StateTimeSpace");
    specs_.approximateSolutions = true;
    specs_.directed = true;
    declareParam<double>("control_period", this, &PolicyPlanner::setControlPeriod, &PolicyPlanner::getControlPeriod,
                         "0.01:0.01:1.0");
}

void PolicyPlanner::setControlPeriod(double period)
{
    // The roll-out appends a state per period until the window's end: the floor bounds a call's states to 100 per s.
    if (!(period >= 0.01 && period <= 1.0))
        throw world::Exception(getName() + ": control_period must be in [0.01, 1] s");
    controlPeriod_ = period;
}

void PolicyPlanner::clear()
{
    Planner::clear();
    lastPath_.reset();
    lastExact_ = false;
}

ompl::base::PlannerStatus PolicyPlanner::solve(const ompl::base::PlannerTerminationCondition &ptc)
{
    const PlanningQuery query = PlanningQuery::read(*this, pis_, PlanningQuery::Needs());
    if (query.status != ompl::base::PlannerStatus::UNKNOWN)
        return query.status;
    const Policy policy = makePolicy(query);
    const double endTime = si_->getStateSpace()->as<StateTimeSpace>()->getTimeMax();
    const auto result = detail::PolicyRollout::run(si_, query.start, *query.goal, policy, controlPeriod_, endTime, ptc);
    lastPath_ = result.path;
    lastExact_ = result.exact;
    return detail::PolicyRollout::report(pdef_, result, getName());
}

void PolicyPlanner::getPlannerData(ompl::base::PlannerData &data) const
{
    Planner::getPlannerData(data);
    if (lastPath_)
        detail::PolicyRollout::addToPlannerData(*lastPath_, lastExact_, data);
}
}  // namespace stplan::planners
