#include "stplan/scenarios/SimulationGenerator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "Text.h"
#include "stplan/scenarios/InputLimits.h"
#include "stplan/world/Exception.h"

namespace stplan::scenarios
{
namespace
{
/** The largest number of obstacles accepted (a guard against typos that would exhaust memory). */
constexpr int MAX_OBSTACLES = 10000;
/** The duration limits, s. */
constexpr double MIN_DURATION = 60.0;
constexpr double MAX_DURATION = 86400.0;
/** Trials start no later than this long before the end of the obstacle process, s. */
constexpr double TRIAL_MARGIN = 40.0;
/** Obstacles whose chord through the square is shorter than this (m) are redrawn. */
constexpr double MIN_CHORD = 0.01;
/** The smallest side of the square accepted, m. */
constexpr double MIN_SIZE = 1.0;
/** A guard against options that would need absurd amounts of memory: the most samples of all tracks together. */
constexpr double MAX_SAMPLES = 20e6;
constexpr double TWO_PI = 6.283185307179586476925286766559;

using detail::formatNumber;
using Options = SimulationGenerator::Options;

/** The point where a ray from position at velocity leaves the square after time t (its exit time), snapped onto
    the face it crosses and clamped into the square against rounding. */
Eigen::Vector2d exitPoint(const Eigen::Vector2d &position, const Eigen::Vector2d &velocity, double t, double size)
{
    Eigen::Vector2d q = position + velocity * t;
    for (int axis = 0; axis < 2; ++axis)
    {
        const double v = velocity[axis];
        if (v != 0.0)
        {
            const double face = v > 0.0 ? size : 0.0;
            if ((face - position[axis]) / v <= t)
                q[axis] = face;  // this axis limits the exit (both do at a corner)
        }
        q[axis] = std::clamp(q[axis], 0.0, size);
    }
    return q;
}

/** An obstacle's draw: its start position and velocity, and the times (s) from the start forwards to the first exit
    and backwards to the entry of the chord it starts on (both 0 for an obstacle that stands still). */
struct ObstacleDraw
{
    Eigen::Vector2d position{0.0, 0.0};
    Eigen::Vector2d velocity{0.0, 0.0};
    double forward{0.0};
    double backward{0.0};
};

/** Draws x, y, heading and speed, in that order, until the obstacle stands still or its chord is not too short. */
ObstacleDraw drawObstacle(std::mt19937_64 &engine, const Options &o)
{
    const double size = o.size;
    ObstacleDraw draw;
    while (true)
    {
        // One draw per statement: the order of evaluation of function arguments is unspecified.
        const double x = size * SimulationGenerator::uniform01(engine);
        const double y = size * SimulationGenerator::uniform01(engine);
        const double heading = TWO_PI * SimulationGenerator::uniform01(engine);
        const double speed = o.speedMin + (o.speedMax - o.speedMin) * SimulationGenerator::uniform01(engine);
        draw.position = Eigen::Vector2d(x, y);
        draw.velocity = speed * Eigen::Vector2d(std::cos(heading), std::sin(heading));
        if (speed == 0.0)
            return draw;
        draw.forward = SimulationGenerator::exitTime(draw.position, draw.velocity, size);
        draw.backward = SimulationGenerator::exitTime(draw.position, -draw.velocity, size);
        if ((draw.forward + draw.backward) * speed >= MIN_CHORD)
            return draw;
    }
}

/** The track of an obstacle that does not move: its position at both ends of the obstacle process. */
world::ObstacleTrack standingTrack(int id, const ObstacleDraw &draw, const Options &o)
{
    world::ObstacleTrack track(id, o.safeDistance);
    track.addSample(0.0, draw.position);
    track.addSample(o.duration, draw.position);
    return track;
}

/** How many samples periodicTrack() stores for a moving obstacle: two per exit before the end, plus the two ends. */
double sampleCount(const ObstacleDraw &draw, double duration)
{
    const double period = draw.forward + draw.backward;
    // Exits happen at forward + k * period < duration, k = 0, 1, ...
    const double exits = draw.forward < duration ? std::floor((duration - draw.forward) / period) + 1.0 : 0.0;
    return 2.0 * exits + 2.0;
}

/** The track of a moving obstacle over [0, duration]: the start, an exit and a re-entry (a jump) at every exit
    time, and the position at the end. */
world::ObstacleTrack periodicTrack(int id, const ObstacleDraw &draw, const Options &o)
{
    const double size = o.size;
    const Eigen::Vector2d centre(0.5 * size, 0.5 * size);
    // The motion is periodic: chord A (through the start position) from a0 to a1, a jump to b0 = 2c - a1,
    // chord B from b0 to b1 = 2c - a0, a jump to a0, and so on; both chords take the same time.
    const Eigen::Vector2d a0 = exitPoint(draw.position, -draw.velocity, draw.backward, size);
    const Eigen::Vector2d a1 = exitPoint(draw.position, draw.velocity, draw.forward, size);
    const Eigen::Vector2d b0 = 2.0 * centre - a1;
    const Eigen::Vector2d b1 = 2.0 * centre - a0;
    const double period = draw.forward + draw.backward;

    world::ObstacleTrack track(id, o.safeDistance);
    track.addSample(0.0, draw.position);
    Eigen::Vector2d entry = draw.position;  // where the current chord was entered (or the start)
    Eigen::Vector2d exit = a1;
    double entryTime = 0.0;
    double exitAt = draw.forward;
    bool onA = true;
    for (long k = 1; exitAt < o.duration; ++k)
    {
        track.addSample(exitAt, exit);
        entry = onA ? b0 : a0;
        exit = onA ? b1 : a1;
        onA = !onA;
        track.addSample(exitAt, entry);
        entryTime = exitAt;
        exitAt = draw.forward + static_cast<double>(k) * period;
    }
    // The position at the end, on the current chord.
    const double fraction = std::clamp((o.duration - entryTime) / (exitAt - entryTime), 0.0, 1.0);
    Eigen::Vector2d last = entry + (exit - entry) * fraction;
    last = last.cwiseMax(0.0).cwiseMin(size);
    track.addSample(o.duration, last);
    return track;
}

/** The scenario's one-line description. */
std::string describe(const Options &o)
{
    return "simulation " + formatNumber(o.size) + "x" + formatNumber(o.size) + " m, " + std::to_string(o.obstacles) +
           " obstacles at " + formatNumber(o.speedMin) + "-" + formatNumber(o.speedMax) + " m/s, seed " +
           std::to_string(o.seed) +
           (o.worldPerTrial ? ", an obstacle process per trial" : ", one obstacle process for all trials");
}
}  // namespace

SimulationGenerator::SimulationGenerator(const Options &options) : options_(options)
{
    const Options &o = options_;
    if (o.obstacles < 0 || o.obstacles > MAX_OBSTACLES)
        throw world::SettingError("obstacles", "must be a whole number >= 0 (and at most " +
                                                   std::to_string(MAX_OBSTACLES) + "), got " +
                                                   std::to_string(o.obstacles));
    if (!std::isfinite(o.speedMin) || o.speedMin < 0.0)
        throw world::SettingError("speed_min", "must be a finite number >= 0 (m/s), got " + formatNumber(o.speedMin));
    if (!std::isfinite(o.speedMax) || o.speedMax < o.speedMin)
        throw world::SettingError("speed_max", "must be a finite number >= speed_min (" + formatNumber(o.speedMin) +
                                                   " m/s), got " + formatNumber(o.speedMax));
    if (o.speedMax > InputLimits::MAX_SPEED)
        throw world::SettingError("speed_max", "must be at most " + formatNumber(InputLimits::MAX_SPEED) +
                                                   " (m/s), got " + formatNumber(o.speedMax));
    if (!std::isfinite(o.size) || o.size < MIN_SIZE)
        throw world::SettingError(
            "size", "must be a number >= " + formatNumber(MIN_SIZE) + " (m), got " + formatNumber(o.size));
    if (o.size > InputLimits::MAX_LENGTH)
        throw world::SettingError(
            "size", "must be at most " + formatNumber(InputLimits::MAX_LENGTH) + " (m), got " + formatNumber(o.size));
    if (!std::isfinite(o.duration) || o.duration < MIN_DURATION || o.duration > MAX_DURATION)
        throw world::SettingError("duration", "must be between " + formatNumber(MIN_DURATION) + " and " +
                                                  formatNumber(MAX_DURATION) + " s (trials start up to duration - " +
                                                  formatNumber(TRIAL_MARGIN) + " s), got " + formatNumber(o.duration));
    if (!std::isfinite(o.safeDistance) || o.safeDistance <= 0.0)
        throw world::SettingError("safe_distance",
                                  "must be a positive number (m), got " + formatNumber(o.safeDistance));
    if (o.safeDistance < InputLimits::MIN_LENGTH || o.safeDistance > InputLimits::MAX_LENGTH)
        throw world::SettingError("safe_distance", "must be between " + formatNumber(InputLimits::MIN_LENGTH) +
                                                       " and " + formatNumber(InputLimits::MAX_LENGTH) + " (m), got " +
                                                       formatNumber(o.safeDistance));
    if (!std::isfinite(o.vMax) || o.vMax <= 0.0)
        throw world::SettingError("v_max", "must be a positive number (m/s), got " + formatNumber(o.vMax));
    if (o.vMax < InputLimits::MIN_V_MAX || o.vMax > InputLimits::MAX_SPEED)
        throw world::SettingError("v_max", "must be between " + formatNumber(InputLimits::MIN_V_MAX) + " and " +
                                               formatNumber(InputLimits::MAX_SPEED) + " (m/s), got " +
                                               formatNumber(o.vMax));
}

double SimulationGenerator::exitTime(const Eigen::Vector2d &position, const Eigen::Vector2d &velocity, double size)
{
    double t = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 2; ++axis)
    {
        const double v = velocity[axis];
        if (v > 0.0)
            t = std::min(t, (size - position[axis]) / v);
        else if (v < 0.0)
            t = std::min(t, -position[axis] / v);
    }
    return std::max(t, 0.0);
}

Scenario SimulationGenerator::generate() const
{
    const Options &o = options_;
    std::mt19937_64 engine(o.seed);
    world::MovingObstacles obstacles;
    double totalSamples = 0.0;
    for (int i = 0; i < o.obstacles; ++i)
    {
        const ObstacleDraw draw = drawObstacle(engine, o);
        if (draw.velocity.isZero())
        {
            obstacles.add(standingTrack(i + 1, draw, o));
            continue;
        }
        totalSamples += sampleCount(draw, o.duration);
        if (totalSamples > MAX_SAMPLES)
            throw world::SettingError("speed_max", "the obstacles would re-enter the square too often (more than " +
                                                       formatNumber(MAX_SAMPLES) +
                                                       " track samples); lower speed_max or duration, or raise size");
        obstacles.add(periodicTrack(i + 1, draw, o));
    }

    const double size = o.size;
    const world::WorkspaceBoundary boundary =
        world::WorkspaceBoundary::rectangle(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(size, size));
    Scenario scenario{"sim",
                      world::World(boundary, std::move(obstacles)),
                      Eigen::Vector2d(0.0, 0.5 * size),
                      Eigen::Vector2d(size, 0.5 * size),
                      world::RobotLimits{o.vMax, o.safeDistance},
                      0.0,
                      o.duration - TRIAL_MARGIN,
                      describe(o),
                      {}};
    if (o.worldPerTrial)
    {
        Options shared = o;
        shared.worldPerTrial = false;
        scenario.trialWorld = [shared](std::uint64_t trialSeed)
        {
            Options trial = shared;
            trial.seed = trialSeed;
            return SimulationGenerator(trial).generate().world;
        };
    }
    return scenario;
}
}  // namespace stplan::scenarios
