#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "stplan/benchmarks/EvalOptions.h"
#include "stplan/benchmarks/TrialResult.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/scenarios/Scenario.h"

namespace stplan::benchmarks
{
/** \brief The paper's closed loop at 10 Hz (docs/DESIGN.md Section 7): observe the obstacles present now, predict them
    at constant velocity (or take the true future, with the oracle option), plan from the robot's current state
    under a wall-clock budget, execute one control period of the plan (holonomic, exact tracking; the robot holds
    its position after a plan ends), and score the executed motion against the ground truth with the exact
    continuous test.

    A trial's start time is drawn from its seed alone, so every planner meets the same situations. The start time
    is redrawn while an obstacle is within its safe distance of the start. */
class ClosedLoopRunner
{
public:
    /** \brief Throws stplan::world::InputError for options out of range. */
    ClosedLoopRunner(const scenarios::Scenario &scenario, const planners::PlannerRegistry &registry,
                     EvalOptions options);

    /** \brief The seed of trial `trial` of a run seeded with `seed`. */
    static std::uint64_t trialSeed(std::uint64_t seed, int trial);

    /** \brief The start time of a trial with this trial seed in the scenario's shared `world` (the world of every
        trial unless the scenario draws a world per trial; `stplan bench` takes its snapshots here). */
    double drawStartTime(std::uint64_t trialSeed) const;

    /** \brief The start time of a trial with this trial seed in `world`: uniform in the scenario's trial window,
        redrawn while an obstacle of `world` is within its safe distance of the start. */
    double drawStartTime(std::uint64_t trialSeed, const world::World &world) const;

    /** \brief Runs one trial of the named planner. Throws stplan::world::InputError for an unknown planner or
       parameter. The result's `feasible` is left at -1: the ceiling belongs to the trial, not to the planner, and
       TrialBatch computes it once per trial (isFeasible). */
    TrialResult runTrial(const std::string &planner, int trial, std::uint64_t seed) const;

    /** \brief The ceiling (FeasibilityCeiling) of trial `trial` of a run seeded with `seed`: whether a path from its
        start to the goal against the ground truth was found, in the world and from the start time runTrial uses. */
    bool isFeasible(int trial, std::uint64_t seed) const;

    /** \brief Creates the named planner with the parameters set, and throws stplan::world::InputError if that fails: a
        check to run before the first trial. */
    void checkPlanner(const std::string &planner) const;

private:
    ompl::base::PlannerPtr makePlanner(const std::string &planner, const ompl::base::SpaceInformationPtr &si) const;
    /** The world of the trial with this seed: the scenario's shared world, or one drawn into *drawn. */
    const world::World &worldOf(std::uint64_t trialSeed, std::optional<world::World> *drawn) const;

    const scenarios::Scenario &scenario_;
    const planners::PlannerRegistry &registry_;
    EvalOptions options_;
};
}  // namespace stplan::benchmarks
