#include "stplan/ompl_ext/ArrivalTimeObjective.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/samplers/informed/RejectionInfSampler.h>

#include <algorithm>
#include <cmath>

#include "stplan/ompl_ext/StateTimeGoalRegion.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace stplan::ext
{
using spaces::StateTimeSpace;

namespace
{
/** The motion validator's slack on the speed limit, so that what it accepts costs a finite amount. */
constexpr double SPEED_SLACK = 1e-9;
/** The heuristics are deflated by this factor so that they stay strictly below the cost of every path. */
constexpr double HEURISTIC_DEFLATION = 1.0 - 1e-6;
/** Attempts per informed sample. */
constexpr unsigned int MAX_SAMPLE_ATTEMPTS = 100;
}  // namespace

ArrivalTimeObjective::ArrivalTimeObjective(const ompl::base::SpaceInformationPtr &si)
    : ompl::base::OptimizationObjective(si)
{
    if (!dynamic_cast<const StateTimeSpace *>(si->getStateSpace().get()))
        throw world::Exception("ArrivalTimeObjective: the state space must be a stplan::spaces::StateTimeSpace");
    description_ = "Arrival time";
    setCostThreshold(identityCost());
    setCostToGoHeuristic([this](const ompl::base::State *state, const ompl::base::Goal *goal)
                         { return timeToGo(state, goal); });
}

double ArrivalTimeObjective::vMax() const
{
    return si_->getStateSpace()->as<StateTimeSpace>()->getVMax();
}

ompl::base::Cost ArrivalTimeObjective::stateCost(const ompl::base::State * /*s*/) const
{
    return identityCost();
}

ompl::base::Cost ArrivalTimeObjective::motionCost(const ompl::base::State *s1, const ompl::base::State *s2) const
{
    if (s1 == nullptr || s2 == nullptr)
        return infiniteCost();
    const auto *a = s1->as<StateTimeSpace::StateType>();
    const auto *b = s2->as<StateTimeSpace::StateType>();
    const double dt = b->time() - a->time();
    const double step = (b->position() - a->position()).cwiseAbs().maxCoeff();
    if (!std::isfinite(dt) || !std::isfinite(step) || dt < 0.0)
        return infiniteCost();
    if (step > vMax() * dt * (1.0 + SPEED_SLACK) + 1e-12)
        return infiniteCost();
    return ompl::base::Cost(dt);
}

ompl::base::Cost ArrivalTimeObjective::motionCostHeuristic(const ompl::base::State *s1,
                                                           const ompl::base::State *s2) const
{
    if (s1 == nullptr || s2 == nullptr)
        return identityCost();  // nothing known: the trivial lower bound (OMPL's FMT may ask without a goal state)
    const ompl::base::Cost cost = motionCost(s1, s2);
    return isFinite(cost) ? ompl::base::Cost(cost.value() * HEURISTIC_DEFLATION) : cost;
}

ompl::base::InformedSamplerPtr ArrivalTimeObjective::allocInformedStateSampler(
    const ompl::base::ProblemDefinitionPtr &probDefn, unsigned int maxNumberCalls) const
{
    return std::make_shared<ompl::base::RejectionInfSampler>(probDefn, std::min(maxNumberCalls, MAX_SAMPLE_ATTEMPTS));
}

bool ArrivalTimeObjective::isSymmetric() const
{
    return false;
}

ompl::base::Cost ArrivalTimeObjective::timeToGo(const ompl::base::State *state, const ompl::base::Goal *goal) const
{
    if (const auto *region = dynamic_cast<const StateTimeGoalRegion *>(goal))
    {
        const Eigen::Vector2d delta = region->getGoalPosition() - state->as<StateTimeSpace::StateType>()->position();
        const double r = region->getThreshold();
        // The nearest point q of the goal disc satisfies |q - p|_inf >= |g - p|_inf - r and
        // |q - p|_inf >= |q - p|_2 / sqrt(2) >= (|g - p|_2 - r) / sqrt(2).
        const double distance = std::max({delta.cwiseAbs().maxCoeff() - r, (delta.norm() - r) / std::sqrt(2.0), 0.0});
        return ompl::base::Cost(distance / vMax() * HEURISTIC_DEFLATION);
    }
    return identityCost();
}
}  // namespace stplan::ext
