#include "stplan/ompl_ext/StateTimeGoalRegion.h"

#include <ompl/base/SpaceInformation.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace stplan::ext
{
using spaces::StateTimeSpace;

StateTimeGoalRegion::StateTimeGoalRegion(const ompl::base::SpaceInformationPtr &si, const Eigen::Vector2d &goal,
                                         double threshold)
    : ompl::base::GoalSampleableRegion(si), goal_(goal), earliestTime_(-std::numeric_limits<double>::infinity())
{
    if (!goal.allFinite() || !std::isfinite(threshold) || threshold < 0.0)
        throw world::Exception("StateTimeGoalRegion: the goal must be finite and the threshold non-negative");
    if (!dynamic_cast<const StateTimeSpace *>(si->getStateSpace().get()))
        throw world::Exception("StateTimeGoalRegion: the state space must be a stplan::spaces::StateTimeSpace");
    setThreshold(threshold);
}

double StateTimeGoalRegion::distanceGoal(const ompl::base::State *state) const
{
    return (state->as<StateTimeSpace::StateType>()->position() - goal_).norm();
}

void StateTimeGoalRegion::sampleGoal(ompl::base::State *state) const
{
    const auto *space = si_->getStateSpace()->as<StateTimeSpace>();
    const double high = space->getTimeMax();
    const double low = std::min(high, std::max(space->getTimeMin(), earliestTime_));
    auto *s = state->as<StateTimeSpace::StateType>();
    for (int attempt = 0; attempt < 10; ++attempt)
    {
        s->set(goal_, Eigen::Vector2d::Zero(), rng_.uniformReal(low, high));
        if (si_->isValid(state))
            return;
    }
}

unsigned int StateTimeGoalRegion::maxSampleCount() const
{
    return maxSampleCount_;
}

void StateTimeGoalRegion::setMaxSampleCount(unsigned int count)
{
    if (count < 1)
        throw world::Exception("StateTimeGoalRegion: the goal sample count must be at least 1");
    maxSampleCount_ = count;
}
}  // namespace stplan::ext
