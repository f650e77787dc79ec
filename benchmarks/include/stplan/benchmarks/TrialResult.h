#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace stplan::benchmarks
{
/** \brief How a trial ended. */
enum class Outcome
{
    GOAL,
    COLLISION,
    TIMEOUT,
    PLANNER_FAILURE
};

/** \brief "goal", "collision", "timeout" or "planner_failure", as written in runs.csv. */
const char *outcomeName(Outcome outcome);

/** \brief The plan one planning call returned: (x, y, t) waypoints, and whether the robot executed it (with the
    realtime option a late plan is not used). */
struct PlannedPath
{
    double time{0.0};
    bool used{false};
    std::vector<Eigen::Vector3d> waypoints;
};

/** \brief One closed-loop trial: a row of runs.csv, plus the executed path (and the plans of its first trials). */
struct TrialResult
{
    std::string planner;
    std::string scenario;
    int trial{0};
    /** The seed this trial's start time was drawn from. */
    std::uint64_t seed{0};
    /** Start time in the obstacle process, s. */
    double startTime{0.0};
    bool success{false};
    Outcome outcome{Outcome::TIMEOUT};
    /** Time to the goal, s; the maximum time (30 s) on failure. */
    double timeCost{0.0};
    /** Length of the executed path, m. */
    double pathLength{0.0};
    /** Smallest distance to a true obstacle centre minus its safe distance (or to a static polygon minus its
        margin) over the executed path, m (negative in a collision; +inf when no obstacle was ever present). */
    double minClearance{0.0};
    /** Mean over control cycles of |a|^2, with a the change of the cycle's mean velocity per period, m^2/s^4. */
    double meanSquaredAcceleration{0.0};
    /** Planning calls whose plan was discarded for missing the control period (realtime option). */
    int deadlineMisses{0};
    /** With the ceiling setting: 1 when a path to the goal against the ground truth was found for this trial's
        start (FeasibilityCeiling), 0 when none was; -1 when not computed. */
    int feasible{-1};
    /** The value of the swept parameter, empty outside a sweep. */
    std::string sweepValue;
    /** Wall-clock time of each planning call, ms. */
    std::vector<double> planMs;
    /** Front-end and back-end share of each planning call, ms (the back end is 0 without an optimizer). */
    std::vector<double> frontMs;
    std::vector<double> backMs;
    /** The executed path as (x, y, t) waypoints. */
    std::vector<Eigen::Vector3d> executed;
    /** Every planning call's plan, for trial < EvalOptions::recordedTrials (empty otherwise). */
    std::vector<PlannedPath> plans;
};
}  // namespace stplan::benchmarks
