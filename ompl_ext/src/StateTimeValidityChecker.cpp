#include "stplan/ompl_ext/StateTimeValidityChecker.h"

#include <ompl/base/SpaceInformation.h>

#include <algorithm>
#include <cmath>

#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace stplan::ext
{
using spaces::StateTimeSpace;

StateTimeValidityChecker::StateTimeValidityChecker(const ompl::base::SpaceInformationPtr &si,
                                                   world::DynamicEnvironmentPtr environment)
    : ompl::base::StateValidityChecker(si), environment_(std::move(environment))
{
    if (!environment_)
        throw world::Exception("StateTimeValidityChecker: no environment");
    if (!dynamic_cast<const StateTimeSpace *>(si->getStateSpace().get()))
        throw world::Exception("StateTimeValidityChecker: the state space must be a stplan::spaces::StateTimeSpace");
    specs_.clearanceComputationType = ompl::base::StateValidityCheckerSpecs::EXACT;
}

bool StateTimeValidityChecker::isAdmissible(const ompl::base::State *state) const
{
    const auto *s = state->as<StateTimeSpace::StateType>();
    const double vMax = si_->getStateSpace()->as<StateTimeSpace>()->getVMax();
    const Eigen::Vector2d p = s->position();
    const Eigen::Vector2d v = s->velocity();
    if (!p.allFinite() || !v.allFinite() || !std::isfinite(s->time()))
        return false;
    if (v.cwiseAbs().maxCoeff() > vMax * (1.0 + 1e-9))
        return false;
    return environment_->boundary().contains(p);
}

bool StateTimeValidityChecker::isValid(const ompl::base::State *state) const
{
    if (!isAdmissible(state))
        return false;
    const auto *s = state->as<StateTimeSpace::StateType>();
    const Eigen::Vector2d p = s->position();
    return environment_->obstacles().isClear(p, s->time()) && environment_->staticObstacles().isClear(p);
}

bool StateTimeValidityChecker::isValid(const ompl::base::State *state, double &dist) const
{
    dist = clearance(state);
    return isValid(state);
}

double StateTimeValidityChecker::clearance(const ompl::base::State *state) const
{
    const auto *s = state->as<StateTimeSpace::StateType>();
    const Eigen::Vector2d p = s->position();
    return std::min({environment_->boundary().signedDistance(p), environment_->obstacles().clearance(p, s->time()),
                     environment_->staticObstacles().clearance(p)});
}
}  // namespace stplan::ext
