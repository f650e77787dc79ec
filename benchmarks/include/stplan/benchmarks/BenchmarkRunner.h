#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "stplan/planners/PlannerRegistry.h"
#include "stplan/scenarios/Scenario.h"

namespace stplan::benchmarks
{
/** \brief Settings of `stplan bench` (docs/DESIGN.md Section 8). */
struct BenchmarkOptions
{
    /** Runs per planner; run j of every planner is the query on snapshot j modulo the number of snapshots. */
    int runs{10};
    /** Wall-clock limit of one planning query, s. OMPL's Benchmark checks it every 0.1 s, so shorter limits end
        at the next multiple of 0.1 s for planners that use their whole budget. The default keeps a bench of several
        planners within a minute; Planner Arena's Progress tab plots nothing below 1 s (`stplan bench` says so). */
    double timeLimit{0.5};
    /** Memory limit of one planning query, MB (OMPL's Benchmark). */
    double memoryLimit{4096.0};
    /** Seeds the snapshot times (the same draw as `stplan eval`'s trial start times). Snapshots are taken in the
        scenario's shared world: for the simulation, the obstacle process of this seed, not the per-trial processes
        that `stplan eval` draws by default. */
    std::uint64_t seed{1};
    /** The snapshot times, s, each in [0, BenchmarkRunner::MAX_SNAPSHOT_TIME]. Empty: `runs` times drawn from the
        seed, as the start times of eval trials 0..runs-1. */
    std::vector<double> snapshotTimes;
    /** A query is solved within this distance of the goal position, m. */
    double goalTolerance{0.3};
    /** The state-time space's time window after the snapshot time, s (sampling planners draw times from it). */
    double horizon{10.0};
    /** The obstacle velocities of the prediction are estimated over this period, s. */
    double observationPeriod{0.1};
    /** Give the planners the ground-truth future instead of the constant-velocity prediction. */
    bool oracle{false};
    /** Planner parameters by name (the declareParam table), applied to every planner that has them. */
    std::map<std::string, std::string> plannerParameters;
};

/** \brief One planner's line of the summary printed after a benchmark. */
struct BenchmarkSummaryRow
{
    std::string planner;
    int runs{0};
    /** Runs with an exact solution. */
    int solved{0};
    /** Runs with only an approximate solution. */
    int approximate{0};
    /** Mean wall-clock time per run, s. */
    double meanTime{0.0};
    /** Mean arrival time after the snapshot time over the solved runs, s (0 when none). */
    double meanArrivalTime{0.0};
};

/** \brief One-shot planning queries on snapshots of a scenario through ompl::tools::Benchmark, written as an OMPL
    benchmark log that `ompl_benchmark_statistics FILE.log -d FILE.db` turns into a Planner Arena database.

    A snapshot is the situation a closed-loop trial starts in: the robot at the scenario's start at rest at the
    snapshot time, the obstacles as observed then and predicted at constant velocity (or their true future with the
    oracle option), the goal position as goal. Every registered planner can be benchmarked by name.

    Besides OMPL's own run properties, every run gets (through the post-run event; each name carries its unit):
    - `snapshot INTEGER`, `snapshot_time_s REAL`: which query it was;
    - `front_end_time_s REAL`, `back_end_time_s REAL`: OptimizingPlanner::addRunProperties's split for an `X+TESDF`
      planner, otherwise the run's whole time and 0;
    - `path_length_m REAL`: the returned path's length in the plane (OMPL's `solution length` is the state space's
      weighted distance, position + 1.5 x time + 0.1 x velocity, not metres);
    - `min_clearance_m REAL`: the exact minimum over the returned path of the distance to an obstacle centre minus
      its safe distance (negative: inside a safe disc), against the obstacles the planner was given (the prediction,
      or the oracle's truth) and the static polygons; `true_min_clearance_m REAL`: the same against the true motion
      of those obstacles (negative: the prediction was wrong where it mattered); `true_min_clearance_all_m REAL`:
      against every true obstacle, including pedestrians that appear after the snapshot, which no planner can know;
      `true_min_clearance_1s_m REAL`: the latter over the path's first second (what a closed loop executes of it);
    - `arrival_time_s REAL`: arrival at the goal after the snapshot time, for exact solutions.
    Empty values (no path, no obstacle) become NULL in the database.

    The log's first line carries the real OMPL version ("OMPL version 1.5.2"), which Debian's build leaves empty. */
class BenchmarkRunner
{
public:
    /** \brief The latest snapshot time (`--at`), s. */
    static constexpr double MAX_SNAPSHOT_TIME = 1e6;
    /** \brief The most time one planner's runs may take together (runs x time limit), s. */
    static constexpr double MAX_PLANNER_SECONDS = 86400.0;
    /** \brief The longest horizon bench may choose by itself (twice the straight-line time to the goal), s: the
        horizon setting's own bound. */
    static constexpr double MAX_DEFAULT_HORIZON = 86400.0;

    /** \brief Throws stplan::world::InputError for options out of range, and for runs x time limit above
        MAX_PLANNER_SECONDS ("--runs N: ..."). */
    BenchmarkRunner(const scenarios::Scenario &scenario, const planners::PlannerRegistry &registry,
                    BenchmarkOptions options);

    /** \brief The snapshot times the runs cycle through, s. */
    const std::vector<double> &snapshotTimes() const { return snapshotTimes_; }

    /** \brief Throws stplan::world::InputError for an unknown planner, a parameter none of them declares, or a value a
        planner rejects: the checks run() makes before any run, for a caller that wants them before opening files. */
    void check(const std::vector<std::string> &plannerNames) const;

    /** \brief Called with the whole log of the planners finished so far, each time one finishes (not after the
        last: run() writes that log itself). A caller that saves it loses no finished planner's runs when a later
        planner crashes the process. */
    using Checkpoint = std::function<void(const std::string &logSoFar)>;

    /** \brief Benchmarks the named planners and writes the log. Throws stplan::world::InputError for an unknown planner
        or parameter (before any run). checkpoint, if given, receives the log after every planner but the last. */
    std::vector<BenchmarkSummaryRow> run(const std::vector<std::string> &plannerNames, std::ostream &log,
                                         const Checkpoint &checkpoint = Checkpoint()) const;

    /** \brief "OMPL version X.Y.Z" from OMPL's version macros. */
    static std::string omplVersionLine();

private:
    const scenarios::Scenario &scenario_;
    const planners::PlannerRegistry &registry_;
    BenchmarkOptions options_;
    std::vector<double> snapshotTimes_;
};
}  // namespace stplan::benchmarks
