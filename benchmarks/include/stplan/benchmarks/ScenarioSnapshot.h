#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "stplan/ompl_ext/MovingObstacles.h"
#include "stplan/scenarios/Scenario.h"

namespace stplan::benchmarks
{
/** \brief One planning query frozen from a scenario: the robot at rest at the start at some time, and what it would
    predict of the obstacles then (or, with the oracle, their true future). The unit of one-shot benchmarks. */
struct ScenarioSnapshot
{
    double time{0.0};
    Eigen::Vector2d start{0.0, 0.0};
    Eigen::Vector2d goal{0.0, 0.0};
    ext::MovingObstacles obstacles;
};

/** \brief count snapshots at the start times the closed-loop runner would draw for trials 0..count-1 of a run
    seeded with seed (so the start is clear of every obstacle). oracle: the true future over [t, t + 40 s] instead of
    the constant-velocity prediction. */
std::vector<ScenarioSnapshot> drawSnapshots(const scenarios::Scenario &scenario, int count, std::uint64_t seed,
                                            bool oracle = false);
}  // namespace stplan::benchmarks
