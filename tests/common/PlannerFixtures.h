#pragma once

#include <gtest/gtest.h>
#include <ompl/geometric/PathGeometric.h>

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <memory>

#include "stplan/ompl_ext/StateTimeMotionValidator.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/MovingObstacles.h"
#include "stplan/world/ObstacleTrack.h"

namespace stplan::test
{
/** The planning horizon of a StateTimeSetup's default Options, s. */
inline double defaultHorizon()
{
    return ext::StateTimeSetup::Options().horizon;
}

/** A setup of boundary and limits among obstacles, planning over horizon (s), without a planner. */
inline std::shared_ptr<ext::StateTimeSetup> makeStateTimeSetup(const world::WorkspaceBoundary &boundary,
                                                               const world::RobotLimits &limits,
                                                               const world::MovingObstacles &obstacles,
                                                               double horizon = defaultHorizon())
{
    ext::StateTimeSetup::Options options;
    options.horizon = horizon;
    auto setup = std::make_shared<ext::StateTimeSetup>(boundary, limits, options);
    setup->setObstacles(obstacles);
    return setup;
}

/** The world of most planner tests: the 10 x 10 m square, a robot of vMax 1.8 m/s per axis and safe distance
    0.3 m, among obstacles, planning over horizon (s), without a planner. */
inline std::shared_ptr<ext::StateTimeSetup> makeSquareSetup(const world::MovingObstacles &obstacles,
                                                            double horizon = defaultHorizon())
{
    return makeStateTimeSetup(world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}),
                              world::RobotLimits{1.8, 0.3}, obstacles, horizon);
}

/** Gives setup a PlannerType on its SpaceInformation; returns setup. */
template <typename PlannerType>
std::shared_ptr<ext::StateTimeSetup> withPlanner(std::shared_ptr<ext::StateTimeSetup> setup)
{
    setup->setPlanner(std::make_shared<PlannerType>(setup->getSpaceInformation()));
    return setup;
}

/** A disc of the given radius (m) at position at t = 0 that moves on at a constant velocity (m/s) forever. */
inline world::ObstacleTrack movingDisc(int id, const Eigen::Vector2d &position, const Eigen::Vector2d &velocity,
                                       double radius = 0.3)
{
    world::ObstacleTrack track(id, radius);
    track.addSample(0.0, position);
    track.setTailVelocity(velocity);
    return track;
}

/** Success when every segment of path passes the setup's exact motion validator; otherwise names the first that
    does not. */
inline ::testing::AssertionResult everySegmentValid(const ext::StateTimeSetup &setup,
                                                    const ompl::geometric::PathGeometric &path)
{
    const auto si = setup.getSpaceInformation();
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
        if (!si->checkMotion(path.getState(i), path.getState(i + 1)))
            return ::testing::AssertionFailure() << "segment " << i << " of " << path.getStateCount() - 1;
    return ::testing::AssertionSuccess();
}

/** The time of the path's last state, s. */
inline double arrivalOf(const ompl::geometric::PathGeometric &path)
{
    return path.getState(path.getStateCount() - 1)->as<spaces::StateTimeSpace::StateType>()->time();
}

/** everySegmentValid() of the setup's solution path. */
inline ::testing::AssertionResult everySegmentValid(const ext::StateTimeSetup &setup)
{
    return everySegmentValid(setup, setup.getSolutionPath());
}

/** The smallest exact clearance (m) of path's segments from the setup's obstacles; infinite for a single state. */
inline double minimumClearance(const ext::StateTimeSetup &setup, const ompl::geometric::PathGeometric &path)
{
    const auto validator =
        std::dynamic_pointer_cast<ext::StateTimeMotionValidator>(setup.getSpaceInformation()->getMotionValidator());
    double clearance = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
        clearance = std::min(clearance, validator->minimumClearance(path.getState(i), path.getState(i + 1)));
    return clearance;
}
}  // namespace stplan::test
