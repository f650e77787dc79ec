#pragma once

#include <Eigen/Core>
#include <vector>

#include "stplan/benchmarks/EvalOptions.h"
#include "stplan/scenarios/Scenario.h"

namespace stplan::benchmarks
{
/** \brief Whether a trial could have been solved at all (the `ceiling` setting, docs/DESIGN.md 7.9): a one-shot
    search for a collision-free path from the trial's start (at rest, at its start time) to the goal disc (the
    goal tolerance) before the trial's time is up, against the ground truth (the whole future known), within the
    robot's per-axis speed limit, the workspace and the static polygons.

    The search is SIPP (planners::SafeIntervalPlanner) on a fine lattice with goal_reach = disc; its witness path is
    then checked again, segment by segment, with the exact motion validator, and must end inside the goal disc
    before the deadline. A witness proves the trial feasible. A miss (no witness on the lattice, or the search's
    time limit) does not prove it infeasible: over many trials the feasible rate is a lower bound on what any
    planner could reach. */
class FeasibilityCeiling
{
public:
    /** \brief The search's lattice and budget. */
    struct Settings
    {
        /** Lattice spacings tried in turn, m, until one gives a witness: a coarse lattice finds most witnesses
            quickly, and a finer one the paths through narrow or short-lived gaps. */
        std::vector<double> resolutions{0.05, 0.025};
        /** Spacing of the departure times tried after a blocked one, s. */
        double departureStep{0.05};
        /** Wall-clock budget of each lattice's search, s; a search cut short finds nothing. Chosen far above what
            the searches take (docs/RESULTS.md, "How long a ceiling search takes"), so that the answer does not
            depend on the machine's speed. */
        double timeLimit{120.0};
    };

    /** \brief What one search found. */
    struct Witness
    {
        /** A path was found and passed the re-check. */
        bool feasible{false};
        /** Its (x, y, t) waypoints, empty without one. */
        std::vector<Eigen::Vector3d> waypoints;
    };

    FeasibilityCeiling(const scenarios::Scenario &scenario, const EvalOptions &options)
        : FeasibilityCeiling(scenario, options, Settings())
    {
    }
    FeasibilityCeiling(const scenarios::Scenario &scenario, const EvalOptions &options, Settings settings);

    /** \brief The search for the trial that starts at startTime in world (the scenario's, or the trial's own). */
    Witness search(const world::World &world, double startTime) const;

private:
    Witness searchOnLattice(const world::World &world, double startTime, double resolution) const;

    const scenarios::Scenario &scenario_;
    EvalOptions options_;
    Settings settings_;
};
}  // namespace stplan::benchmarks
