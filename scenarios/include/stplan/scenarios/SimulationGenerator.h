#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "stplan/scenarios/Scenario.h"

namespace stplan::scenarios
{
/** \brief The paper's simulated scenario (Sec. V-A, docs/DESIGN.md Section 7): a square workspace [0, size]^2 with
    moving disc obstacles that never leave it.

    Each obstacle starts at a uniformly random position in the square with a uniformly random heading and a speed
    drawn uniformly from [speedMin, speedMax], and moves in a straight line. When it leaves the square at a point q
    it re-enters at the antipodal point centre - (q - centre) with the same velocity; the exit time is solved
    exactly and the re-entry is stored as two samples with the same time (a jump) in its world::ObstacleTrack. Tracks
    cover [0, duration]. The robot starts at (0, size/2) and its goal is (size, size/2); a trial may start anywhere
    in [0, duration - 40 s] (a trial lasts at most 30 s, plus a 5 s planning horizon and some slack).

    A consequence of the antipodal rule: the line of motion keeps its offset from the centre up to sign, so every
    obstacle runs forever over the same two chords, which are point reflections of each other through the centre.
    An obstacle whose chord would be shorter than 1 cm (it would jump between two opposite corners many times a
    second; the probability is below 1e-6 per obstacle) is redrawn.

    Random numbers come from std::mt19937_64 seeded with Options::seed, turned into doubles in [0, 1) by this class
    itself (not by std::uniform_real_distribution, whose output differs between standard libraries), so a seed gives
    the same scenario everywhere. Per obstacle the draws are: x, y, heading, speed. */
class SimulationGenerator
{
public:
    /** \brief The parameters of the simulation. The defaults are the paper's. A field's setting name, the key of
        ScenarioOptions::overrides and the name stplan::world::SettingError gives, is in brackets. */
    struct Options
    {
        /** Number of obstacles, at least 0 and at most 10000 (setting `obstacles`). */
        int obstacles{40};
        /** Lowest obstacle speed, m/s, at least 0 (setting `speed_min`). */
        double speedMin{1.2};
        /** Highest obstacle speed, m/s, at least speedMin and at most 1e4 (setting `speed_max`). */
        double speedMax{1.8};
        /** Side of the square workspace, m, at least 1 and at most 1e6 (setting `size`). */
        double size{10.0};
        /** Time span of the obstacle process, s, at least 60 and at most 86400 (setting `duration`). */
        double duration{600.0};
        /** Centre-to-centre safe distance C_s between the robot and every obstacle, m, positive; it is also every
            obstacle's radius (setting `safe_distance`). In [1e-6, 1e6] (InputLimits). */
        double safeDistance{0.3};
        /** Robot speed limit per axis, m/s, in [1e-3, 1e4] (setting `v_max`, InputLimits). */
        double vMax{1.8};
        /** Seed of the obstacle process (ScenarioOptions::seed). */
        std::uint64_t seed{1};
        /** When true (the default), generate() sets Scenario::trialWorld: every trial of an evaluation draws an
            obstacle process of its own from its trial seed, so the trials are independent. When false, all
            trials share the process drawn from `seed` and differ only in their start time; its 2 x obstacles
            chords are then the same in every trial, and one chord that runs along the start-goal line is met in
            every trial (setting `world_per_trial`). */
        bool worldPerTrial{true};
    };

    /** \brief Checks the options; throws stplan::world::SettingError naming the offending setting, e.g. "obstacles:
       must be a whole number >= 0 (and at most 10000), got -1". */
    explicit SimulationGenerator(const Options &options);

    /** \brief The options this generator was built with. */
    const Options &options() const { return options_; }

    /** \brief Draws the scenario: `world` from `seed`, and with worldPerTrial a trialWorld that draws the same
        simulation from the trial's seed instead. The same options (seed included) always give the same scenario. Throws
        stplan::world::SettingError naming speed_max when the tracks would need more than 20 million samples in all
        (very fast obstacles in a small square for a long time). */
    Scenario generate() const;

    /** \brief The time (s, >= 0, +inf when velocity is zero) at which a point at position, inside the square
        [0, size]^2, moving at velocity (m/s) leaves the square. */
    static double exitTime(const Eigen::Vector2d &position, const Eigen::Vector2d &velocity, double size);

    /** \brief A double uniformly distributed in [0, 1) from the top 53 bits of one 64-bit engine output. */
    static double uniform01(std::mt19937_64 &engine) { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }

private:
    Options options_;
};
}  // namespace stplan::scenarios
