#pragma once

#include <ompl/geometric/SimpleSetup.h>

#include "stplan/ompl_ext/StateTimeGoalRegion.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/DynamicEnvironment.h"
#include "stplan/world/RobotLimits.h"

namespace stplan::ext
{
OMPL_CLASS_FORWARD(StateTimeSetup);

/** \brief A SimpleSetup for state-time planning among moving obstacles: it builds the StateTimeSpace from the
    workspace and the robot's limits, and installs the exact StateTimeValidityChecker and StateTimeMotionValidator
    over one shared DynamicEnvironment. A closed-loop user calls setObstacles() and setQuery() every cycle.

    OMPL's own planners assume that a motion valid one way is valid the other, which forward-only time breaks:
    BKPIECE1, BiEST, SBL, RRTConnect and the PRMs report paths that run back in time. So setup() (which solve()
    calls) puts every planner that does not check its own paths (see SelfValidatingPlanner) inside a
    ValidatedPlanner, which cuts each reported path at its first segment the exact motion validator rejects. After
    setup(), getPlanner() is that guard and its getInnerPlanner() the planner that was set. Options::validatePlanners
    = false turns this off (for a planner known to check its paths, or to study what OMPL returns unguarded).

    \code
    stplan::ext::StateTimeSetup setup(boundary, {1.8, 0.3});
    setup.setObstacles(prediction);
    setup.setQuery(start, velocity, t, goal);
    setup.setPlanner(planner);
    setup.solve(0.1);
    \endcode */
class StateTimeSetup : public ompl::geometric::SimpleSetup
{
public:
    struct Options
    {
        /** A query is solved within this distance of the goal position, m. */
        double goalTolerance{0.3};
        /** Length of the time sampling window after the start, s (sampling planners draw times from it). */
        double horizon{5.0};
        /** Wrap planners that do not check their own paths in a ValidatedPlanner at setup(). */
        bool validatePlanners{true};
    };

    StateTimeSetup(const world::WorkspaceBoundary &boundary, const world::RobotLimits &limits, const Options &options);
    StateTimeSetup(const world::WorkspaceBoundary &boundary, const world::RobotLimits &limits)
        : StateTimeSetup(boundary, limits, Options())
    {
    }

    const spaces::StateTimeSpacePtr &getStateTimeSpace() const { return space_; }
    const world::DynamicEnvironmentPtr &getEnvironment() const { return environment_; }
    const world::RobotLimits &getLimits() const { return limits_; }
    const Options &getOptions() const { return options_; }

    /** \brief SimpleSetup::setup(), after putting a planner that is not a SelfValidatingPlanner (also the one from
        the planner allocator, or OMPL's default) inside a ValidatedPlanner, unless Options::validatePlanners is
        false. */
    void setup() override;

    /** \brief Replaces the obstacles that validity is checked against. */
    void setObstacles(world::MovingObstacles obstacles);

    /** \brief Starts a new query from (p, v, t) to the goal position: moves the time window to [t, t + horizon],
        sets the start state (its velocity clamped to +-vMax per axis) and a StateTimeGoalRegion, and clears
        previous solutions. */
    void setQuery(const Eigen::Vector2d &position, const Eigen::Vector2d &velocity, double time,
                  const Eigen::Vector2d &goal);

private:
    spaces::StateTimeSpacePtr space_;
    world::DynamicEnvironmentPtr environment_;
    world::RobotLimits limits_;
    Options options_;
};
}  // namespace stplan::ext
