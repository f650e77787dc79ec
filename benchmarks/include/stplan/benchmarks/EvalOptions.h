#pragma once

#include <map>
#include <string>

namespace stplan::benchmarks
{
/** \brief Settings of the closed-loop evaluation (docs/DESIGN.md Section 7). Set from the command line with
    `--set key=value` (the key is given after each field); EvalOptionTable holds each field's key and range, and a
    new field needs a row there. */
struct EvalOptions
{
    /** control_period: the robot executes this much of each plan before planning again, s. */
    double controlPeriod{0.1};
    /** max_time: a trial that has not reached the goal after this long is a timeout, s. */
    double maxTime{30.0};
    /** goal_tolerance: success is being within this distance of the goal position, m. */
    double goalTolerance{0.3};
    /** time_limit: wall-clock budget of one planning call (the termination condition), s. */
    double timeLimit{0.1};
    /** horizon: the time window after now that the state-time space samples from, s. */
    double horizon{5.0};
    /** oracle: give the planner the ground-truth future instead of the constant-velocity prediction. */
    bool oracle{false};
    /** realtime: a planning call that takes longer than the control period is discarded and the robot keeps
        executing its previous plan (counted as a deadline miss). Off: every plan is used however long it took. */
    bool realtime{false};
    /** safety_margin: added to every obstacle's safe distance in what the planner is told (not in the scoring), m.
        A margin absorbs prediction error at the price of narrower gaps; an obstacle nearer than C_s + margin now gets
        only the margin that keeps the robot outside its disc. 0 plans with C_s itself, as the paper. */
    double safetyMargin{0.0};
    /** planned_velocity: the velocity the next planning call starts from, when a control period ends on a state of
        the plan it executed: that state's velocity as the plan gives it (for a Timed-ESDF plan the optimized v_i of
        the smooth trajectory the robot tracks) instead of the velocity of the straight piece just executed. Off,
        and always when the period ends between two states: the executed piece's velocity. Only planners that read
        the start velocity (the back end) can tell the difference. */
    bool plannedVelocity{false};
    /** recorded_trials: the trials whose every planning call's plan goes into plans.csv and whose true obstacles go
        into scenes.csv: trial < recorded_trials (of every setting and planner). A whole number; 0 records none. */
    double recordedTrials{3.0};
    /** ceiling: for every trial, also search for a path that reaches the goal against the ground truth
        (FeasibilityCeiling): runs.csv gets a `feasible` column, the summaries a `feasible_rate`. */
    bool ceiling{false};
    /** planner.NAME: planner parameters, set by name through the planner's declareParam table. */
    std::map<std::string, std::string> plannerParameters;
};
}  // namespace stplan::benchmarks
