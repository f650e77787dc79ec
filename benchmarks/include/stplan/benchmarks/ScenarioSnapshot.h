#pragma once

#include <ompl/geometric/PathGeometric.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/scenarios/Scenario.h"
#include "stplan/world/MovingObstacles.h"

namespace stplan::benchmarks
{
/** \brief One planning query frozen from a scenario: the robot at rest at the start at some time, and what it would
    predict of the obstacles then (or, with the oracle, their true future). The unit of one-shot benchmarks. */
struct ScenarioSnapshot
{
    double time{0.0};
    Eigen::Vector2d start{0.0, 0.0};
    Eigen::Vector2d goal{0.0, 0.0};
    world::MovingObstacles obstacles;
};

/** \brief count snapshots at the start times the closed-loop runner would draw for trials 0..count-1 of a run
    seeded with seed (so the start is clear of every obstacle). oracle: the true future over [t, t + 40 s] instead of
    the constant-velocity prediction. */
std::vector<ScenarioSnapshot> drawSnapshots(const scenarios::Scenario &scenario, int count, std::uint64_t seed,
                                            bool oracle = false);

/** \brief A snapshot with a planner's path for it: the back-end benchmarks' input. */
struct PlannedSnapshot
{
    ScenarioSnapshot snapshot;
    std::shared_ptr<ompl::geometric::PathGeometric> path;
    /** Whether the path is an exact solution (it reaches the goal). */
    bool exact{false};
};

/** \brief Plans each snapshot on setup (the robot at rest) with a fresh instance of the registered planner
    plannerName under budget seconds, and keeps the snapshots it found an exact or approximate path for. */
std::vector<PlannedSnapshot> planSnapshots(ext::StateTimeSetup &setup, const std::vector<ScenarioSnapshot> &snapshots,
                                           const std::string &plannerName, double budget);
}  // namespace stplan::benchmarks
