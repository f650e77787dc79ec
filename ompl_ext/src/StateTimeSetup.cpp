#include "stplan/ompl_ext/StateTimeSetup.h"

#include <ompl/base/ScopedState.h>
#include <ompl/tools/config/SelfConfig.h>

#include <cmath>

#include "stplan/ompl_ext/StateTimeMotionValidator.h"
#include "stplan/ompl_ext/StateTimeValidityChecker.h"
#include "stplan/ompl_ext/ValidatedPlanner.h"
#include "stplan/world/Exception.h"

namespace stplan::ext
{
namespace
{
spaces::StateTimeSpacePtr makeSpace(const world::WorkspaceBoundary &boundary, const world::RobotLimits &limits,
                                    const StateTimeSetup::Options &options)
{
    if (!std::isfinite(options.horizon) || options.horizon <= 0.0)
        throw world::Exception("StateTimeSetup: the horizon must be positive");
    if (!std::isfinite(options.goalTolerance) || options.goalTolerance < 0.0)
        throw world::Exception("StateTimeSetup: the goal tolerance must not be negative");
    spaces::StateTimeSpace::Options spaceOptions;
    spaceOptions.positionMin = boundary.lowerCorner();
    spaceOptions.positionMax = boundary.upperCorner();
    spaceOptions.vMax = limits.vMax;
    spaceOptions.timeMin = 0.0;
    spaceOptions.timeMax = options.horizon;
    return std::make_shared<spaces::StateTimeSpace>(spaceOptions);
}
}  // namespace

StateTimeSetup::StateTimeSetup(const world::WorkspaceBoundary &boundary, const world::RobotLimits &limits,
                               const Options &options)
    : ompl::geometric::SimpleSetup(makeSpace(boundary, limits, options)),
      space_(std::static_pointer_cast<spaces::StateTimeSpace>(getStateSpace())),
      environment_(std::make_shared<world::DynamicEnvironment>(boundary, world::MovingObstacles())),
      limits_(limits),
      options_(options)
{
    si_->setStateValidityChecker(std::make_shared<StateTimeValidityChecker>(si_, environment_));
    si_->setMotionValidator(std::make_shared<StateTimeMotionValidator>(si_, environment_));
    // Planners that step by the longest valid segment (RRT's range) get 1 % of the workspace's extent.
    si_->setStateValidityCheckingResolution(0.01);
    si_->setup();
}

void StateTimeSetup::setup()
{
    if (options_.validatePlanners)
    {
        // The planner SimpleSetup::setup() would otherwise make, made here so that it can be wrapped first.
        if (!planner_ && pa_)
            planner_ = pa_(si_);
        if (!planner_)
            planner_ = ompl::tools::SelfConfig::getDefaultPlanner(getGoal());
        if (!isSelfValidating(planner_))
        {
            planner_ = std::make_shared<ValidatedPlanner>(si_, planner_);
            configured_ = false;
        }
    }
    ompl::geometric::SimpleSetup::setup();
}

void StateTimeSetup::setObstacles(world::MovingObstacles obstacles)
{
    environment_->setObstacles(std::move(obstacles));
}

void StateTimeSetup::setQuery(const Eigen::Vector2d &position, const Eigen::Vector2d &velocity, double time,
                              const Eigen::Vector2d &goal)
{
    if (!position.allFinite() || !velocity.allFinite() || !std::isfinite(time) || !goal.allFinite())
        throw world::Exception("StateTimeSetup: the query has a non-finite value");
    space_->setTimeBounds(time, time + options_.horizon);
    ompl::base::ScopedState<spaces::StateTimeSpace> start(space_);
    // The start's velocity annotates the motion that arrives there; clamp it to the bounds so that rounding in a
    // velocity computed as displacement / time does not make the start state fail satisfiesBounds().
    start->set(position, velocity.cwiseMax(-limits_.vMax).cwiseMin(limits_.vMax), time);
    clear();
    setStartState(start);
    auto region = std::make_shared<StateTimeGoalRegion>(si_, goal, options_.goalTolerance);
    const double travel = (goal - position).cwiseAbs().maxCoeff() / limits_.vMax;
    region->setEarliestTime(time + travel);
    setGoal(region);
}
}  // namespace stplan::ext
