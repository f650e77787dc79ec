#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>

#include "stplan/world/RobotLimits.h"
#include "stplan/world/World.h"

namespace stplan::scenarios
{
/** \brief A navigation task among moving obstacles: the world (boundary and ground-truth tracks), the robot's start
    and goal positions and limits, and the window of the obstacle process in which a trial may start. */
struct Scenario
{
    /** Short name: "sim", a sequence name, or the file's stem. */
    std::string name;
    world::World world;
    Eigen::Vector2d start{0.0, 0.0};
    Eigen::Vector2d goal{0.0, 0.0};
    world::RobotLimits limits;
    /** Earliest trial start time, s. */
    double trialTimeBegin{0.0};
    /** Latest trial start time, s (a trial may run on past the last sample: obstacles are then absent). */
    double trialTimeEnd{0.0};
    /** One line for logs and results: where it came from and the choices made reading it. */
    std::string description;
    /** When set, every trial plays in a world of its own, drawn from the trial's seed, so that trials are
        independent draws (the simulation's default); when empty, every trial shares `world` (a recorded sequence,
        or the simulation with the setting world_per_trial = 0). */
    std::function<world::World(std::uint64_t trialSeed)> trialWorld;

    /** \brief The world of the trial with this seed: trialWorld(trialSeed) when set, `world` otherwise. */
    world::World worldForTrial(std::uint64_t trialSeed) const { return trialWorld ? trialWorld(trialSeed) : world; }
};
}  // namespace stplan::scenarios
