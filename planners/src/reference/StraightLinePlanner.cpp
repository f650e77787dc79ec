#include "stplan/planners/reference/StraightLinePlanner.h"

#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>

#include <cmath>

#include "stplan/planners/PlanningQuery.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace stplan::planners
{
using spaces::StateTimeSpace;

StraightLinePlanner::StraightLinePlanner(const ompl::base::SpaceInformationPtr &si)
    : ompl::base::Planner(si, "Straight")
{
    if (!dynamic_cast<const StateTimeSpace *>(si->getStateSpace().get()))
        throw world::Exception("Straight: the state space must be a stplan::spaces::StateTimeSpace");
    specs_.approximateSolutions = false;
    specs_.directed = true;
    declareParam<double>("speed_fraction", this, &StraightLinePlanner::setSpeedFraction,
                         &StraightLinePlanner::getSpeedFraction, "0.05:0.05:1.0");
}

StraightLinePlanner::~StraightLinePlanner()
{
    freeStates();
}

void StraightLinePlanner::freeStates()
{
    if (lastStart_)
        si_->freeState(lastStart_);
    if (lastEnd_)
        si_->freeState(lastEnd_);
    lastStart_ = lastEnd_ = nullptr;
}

void StraightLinePlanner::setSpeedFraction(double fraction)
{
    if (!(fraction > 0.0 && fraction <= 1.0))
        throw world::Exception("Straight: speed_fraction must be in (0, 1]");
    speedFraction_ = fraction;
}

void StraightLinePlanner::clear()
{
    Planner::clear();
    freeStates();
    lastExact_ = false;
}

ompl::base::PlannerStatus StraightLinePlanner::solve(const ompl::base::PlannerTerminationCondition &ptc)
{
    // Every call is a fresh motion from the first valid start; the obstacles are the motion validator's business,
    // so the validity checker is not read.
    const PlanningQuery query =
        PlanningQuery::read(*this, pis_, {ompl::base::PlannerStatus::UNKNOWN, /*fromFirstStart=*/true});
    if (query.status != ompl::base::PlannerStatus::UNKNOWN)
        return query.status;
    const ext::StateTimeGoalRegion *goal = query.goal;
    const ompl::base::State *start = query.start;
    if (ptc())
        return ompl::base::PlannerStatus::TIMEOUT;

    const auto *s = start->as<StateTimeSpace::StateType>();
    const double vMax = si_->getStateSpace()->as<StateTimeSpace>()->getVMax() * speedFraction_;
    const Eigen::Vector2d delta = goal->getGoalPosition() - s->position();
    const double duration = delta.cwiseAbs().maxCoeff() / vMax;

    freeStates();
    lastStart_ = si_->cloneState(start);
    lastEnd_ = si_->allocState();
    if (duration <= 0.0)
    {
        // Already at the goal position: the start itself is the solution.
        auto path = std::make_shared<ompl::geometric::PathGeometric>(si_, start);
        si_->copyState(lastEnd_, start);
        lastExact_ = true;
        pdef_->addSolutionPath(path, false, 0.0, getName());
        return ompl::base::PlannerStatus::EXACT_SOLUTION;
    }
    const Eigen::Vector2d velocity = delta / duration;
    lastStart_->as<StateTimeSpace::StateType>()->setVelocity(velocity);
    lastEnd_->as<StateTimeSpace::StateType>()->set(goal->getGoalPosition(), velocity, s->time() + duration);

    lastExact_ = si_->checkMotion(lastStart_, lastEnd_);
    if (!lastExact_)
        return ompl::base::PlannerStatus::ABORT;
    pdef_->addSolutionPath(std::make_shared<ompl::geometric::PathGeometric>(si_, lastStart_, lastEnd_), false, 0.0,
                           getName());
    return ompl::base::PlannerStatus::EXACT_SOLUTION;
}

void StraightLinePlanner::getPlannerData(ompl::base::PlannerData &data) const
{
    Planner::getPlannerData(data);
    if (!lastStart_ || !lastEnd_)
        return;
    data.addStartVertex(ompl::base::PlannerDataVertex(lastStart_));
    if (lastExact_)
        data.addGoalVertex(ompl::base::PlannerDataVertex(lastEnd_));
    else
        data.addVertex(ompl::base::PlannerDataVertex(lastEnd_));
    data.addEdge(ompl::base::PlannerDataVertex(lastStart_), ompl::base::PlannerDataVertex(lastEnd_));
}
}  // namespace stplan::planners
