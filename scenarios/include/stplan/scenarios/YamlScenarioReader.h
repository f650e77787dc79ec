#pragma once

#include <optional>
#include <string>

#include "stplan/scenarios/Scenario.h"

namespace stplan::scenarios
{
/** \brief Reads a hand-written scenario from a YAML file: a workspace boundary, the robot's start, goal and limits,
    and obstacles that move at constant velocity.

    \code{.yaml}
    name: gap_wall            # optional, default: the file's stem
    boundary: {shape: rectangle, lower: [0, 0], upper: [10, 10]}   # or {shape: circle, center: [5, 5], radius: 5}
    start: [0, 5]             # m, inside the boundary
    goal: [10, 5]             # m, inside the boundary
    limits: {v_max: 1.8, safe_distance: 0.3}   # m/s per axis and m; both optional, these are the defaults
    duration: 60              # s, how long obstacles exist; optional, default 60
    trial_time: [0, 0]        # s, the window of trial start times; optional, default [0, 0]
    obstacles:                # optional, may be empty
      - {start: [5, 0], velocity: [0, 1], radius: 0.3, appear: 0, disappear: 60}
    static_obstacles:         # optional, may be empty: simple polygons that never move
      - {polygon: [[4, 4], [6, 4], [6, 4.5], [4, 4.5]], margin: 0.1}
    \endcode

    Every obstacle moves in a straight line from `start` (m) at time `appear` (s) at `velocity` (m/s) until
    `disappear` (s), and exists only in between; `radius` (m) is its centre-to-centre safe distance to the robot.
    radius, appear and disappear are optional: their defaults are limits.safe_distance, 0 and duration. Obstacles
    get the ids 1, 2, ... in file order. A static obstacle is a simple polygon (at least three [x, y] vertices in m,
    either orientation, no self-intersection, positive area) that the robot must keep `margin` (m, optional,
    default 0) away from; a start or goal closer than that is an error.

    Every error throws stplan::world::InputError("FILE:LINE: reason") with a 1-based line: YAML syntax errors, a missing
    required key (boundary, start, goal; shape and its keys in boundary; start and velocity in an obstacle), an
    unknown or repeated key, a value of the wrong type, a number that is not finite, a radius, duration or limit
    that is not positive, an empty rectangle, trial_time or an obstacle's life that ends before it begins, a start
    or goal outside the boundary, and a start or goal inside an obstacle at the first trial start time,
    trial_time[0]. A file that cannot be read throws world::InputError("FILE: cannot open"); one whose collections nest more
    than 32 levels deep (the format needs 5) throws world::InputError("FILE:LINE: nested deeper than 32 levels") before it is
    loaded.

    Ranges (InputLimits; a value outside throws world::InputError("FILE:LINE: WHAT must be at most/least ...")): every
    coordinate (boundary lower, upper and center, start, goal, obstacle start, polygon vertices) within +-1e6 m; an
    obstacle's velocity within +-1e4 m/s per axis; appear, disappear and trial_time within +-1e7 s; duration in (0,
    1e7] s; limits.v_max in [1e-3, 1e4] m/s; limits.safe_distance, every radius and the boundary radius in [1e-6,
    1e6] m; a margin in [0, 1e6] m. Expansion: at most 10,000 obstacles, 100,000 polygon vertices in all and 64 MiB
    per file. */
class YamlScenarioReader
{
public:
    /** \brief Values that replace the file's own (the scenario settings safe_distance and v_max). */
    struct Options
    {
        /** Replaces limits.safe_distance (m), and with it the radius of the obstacles that do not give one. */
        std::optional<double> safeDistance;
        /** Replaces limits.v_max (m/s). */
        std::optional<double> vMax;
    };

    /** \brief A reader that takes every value from the file. */
    YamlScenarioReader() = default;
    /** \brief A reader with overrides; throws stplan::world::SettingError naming safe_distance or v_max unless they are
        in the ranges of limits.safe_distance ([1e-6, 1e6] m) and limits.v_max ([1e-3, 1e4] m/s). */
    explicit YamlScenarioReader(const Options &options);

    /** \brief Reads and checks the file at path. */
    Scenario read(const std::string &path) const;

private:
    Options options_;
};
}  // namespace stplan::scenarios
