#include "stplan/ompl_ext/StateTimeMotionValidator.h"

#include <ompl/base/SpaceInformation.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "stplan/ompl_ext/StateTimeValidityChecker.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace stplan::ext
{
using spaces::StateTimeSpace;

namespace
{
/** Relative slack on the speed limit, so that a motion planned at exactly vMax is not rejected for rounding. */
constexpr double SPEED_SLACK = 1e-9;
}  // namespace

StateTimeMotionValidator::StateTimeMotionValidator(const ompl::base::SpaceInformationPtr &si,
                                                   world::DynamicEnvironmentPtr environment)
    : ompl::base::MotionValidator(si), environment_(std::move(environment))
{
    if (!environment_)
        throw world::Exception("StateTimeMotionValidator: no environment");
    if (!dynamic_cast<const StateTimeSpace *>(si->getStateSpace().get()))
        throw world::Exception("StateTimeMotionValidator: the state space must be a stplan::spaces::StateTimeSpace");
}

bool StateTimeMotionValidator::isAdmissible(const ompl::base::State *s1, const ompl::base::State *s2) const
{
    const auto *a = s1->as<StateTimeSpace::StateType>();
    const auto *b = s2->as<StateTimeSpace::StateType>();
    const double dt = b->time() - a->time();
    if (!(dt > 0.0) || !std::isfinite(dt))
        return false;
    const Eigen::Vector2d dp = b->position() - a->position();
    const double vMax = si_->getStateSpace()->as<StateTimeSpace>()->getVMax();
    return dp.cwiseAbs().maxCoeff() <= vMax * dt * (1.0 + SPEED_SLACK) + 1e-12;
}

bool StateTimeMotionValidator::isMotionClear(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1,
                                             double t1) const
{
    std::size_t hint = blockerHint_.load(std::memory_order_relaxed);
    const bool clear = environment_->isMotionClear(p0, t0, p1, t1, &hint);
    if (!clear)
        blockerHint_.store(hint, std::memory_order_relaxed);
    return clear;
}

bool StateTimeMotionValidator::checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const
{
    const auto *a = s1->as<StateTimeSpace::StateType>();
    const auto *b = s2->as<StateTimeSpace::StateType>();
    // With our own checker, the end states need only their obstacle-free part checked: the exact segment tests
    // below cover the end points. Any other checker is asked as it is.
    const auto *checker = dynamic_cast<const StateTimeValidityChecker *>(si_->getStateValidityChecker().get());
    const auto endValid = [&](const ompl::base::State *s)
    { return checker != nullptr ? checker->isAdmissible(s) : si_->isValid(s); };
    const bool valid = isAdmissible(s1, s2) && endValid(s1) && endValid(s2) &&
                       isMotionClear(a->position(), a->time(), b->position(), b->time()) &&
                       environment_->staticObstacles().minimumClearance(a->position(), b->position()) >= 0.0;
    if (valid)
        ++valid_;
    else
        ++invalid_;
    return valid;
}

bool StateTimeMotionValidator::checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                                           std::pair<ompl::base::State *, double> &lastValid) const
{
    const auto *a = s1->as<StateTimeSpace::StateType>();
    const auto *b = s2->as<StateTimeSpace::StateType>();
    double fraction = 1.0;
    if (!isAdmissible(s1, s2) || !si_->isValid(s1))
        fraction = 0.0;
    else
    {
        const double t1 = a->time();
        const double dt = b->time() - t1;
        fraction = environment_->boundary().insideFraction(a->position(), b->position());
        const double contact = environment_->obstacles().firstContactTime(a->position(), t1, b->position(), b->time());
        if (std::isfinite(contact))
            fraction = std::min(fraction, (contact - t1) / dt);
        fraction =
            std::min(fraction, environment_->staticObstacles().firstContactFraction(a->position(), b->position()));
        if (fraction >= 1.0)
        {
            // The path is clear; the end state must still be valid by itself (its velocity annotation).
            if (si_->isValid(s2))
            {
                ++valid_;
                return true;
            }
            fraction = 1.0 - 1e-9;
        }
        fraction = std::max(0.0, fraction - 1e-9);
    }
    if (lastValid.first != nullptr)
    {
        si_->getStateSpace()->interpolate(s1, s2, fraction, lastValid.first);
        auto *last = lastValid.first->as<StateTimeSpace::StateType>();
        last->setVelocity(a->velocity());
    }
    lastValid.second = fraction;
    ++invalid_;
    return false;
}

double StateTimeMotionValidator::minimumClearance(const ompl::base::State *s1, const ompl::base::State *s2) const
{
    const auto *a = s1->as<StateTimeSpace::StateType>();
    const auto *b = s2->as<StateTimeSpace::StateType>();
    return std::min(environment_->obstacles().minimumClearance(a->position(), a->time(), b->position(), b->time()),
                    environment_->staticObstacles().minimumClearance(a->position(), b->position()));
}
}  // namespace stplan::ext
