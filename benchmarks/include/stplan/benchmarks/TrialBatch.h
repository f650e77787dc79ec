#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "stplan/benchmarks/EvalOptions.h"
#include "stplan/benchmarks/TrialResult.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/scenarios/Scenario.h"

namespace stplan::benchmarks
{
/** \brief One point of an evaluation: a scenario and the closed-loop settings, labelled with the value of the swept
    parameter (empty for a plain eval). */
struct EvalSetting
{
    std::string value;
    scenarios::Scenario scenario;
    EvalOptions options;
};

/** \brief The i-th of n disjoint slices of a batch's trials (0 <= index < count): trial job k belongs to slice
    k mod count, so shards are balanced across settings and planners. */
struct Shard
{
    int index{0};
    int count{1};
};

/** \brief One trial to run: a setting, a planner and a trial number. */
struct TrialJob
{
    std::size_t setting;
    std::size_t planner;
    int trial;
};

/** \brief Every trial of an evaluation or a sweep (settings x planners x trials), in one canonical order, run on a
    pool of threads. Trials are independent (each builds its own SpaceInformation and planner) and each trial's
    start time depends only on the seed and the trial number, so the results of deterministic planners do not
    depend on the number of threads or on sharding. */
class TrialBatch
{
public:
    /** \brief The most trials (settings x planners x trials) one batch may expand to. */
    static constexpr long long MAX_TRIALS = 1000000;

    /** \brief The most control periods all trials of a batch may run together (each keeps its executed state and
        planning time in memory until the files are written): 10 times the paper's full reproduction. */
    static constexpr double MAX_CONTROL_PERIODS = 5e7;
    /** \brief The most planning calls the recorded trials (recorded_trials) may make: their plans go into
        plans.csv. */
    static constexpr double MAX_RECORDED_CALLS = 5e6;
    /** \brief The most rows scenes.csv may get: every track of a recorded trial every 0.2 s over max_time. */
    static constexpr double MAX_SCENE_ROWS = 2e7;
    /** \brief The most track samples the settings' worlds and one world per thread may hold at once (about 2.4 GB). */
    static constexpr double MAX_WORLD_SAMPLES = 1e8;

    /** \brief Throws stplan::world::InputError if settings x planners x trials is more than MAX_TRIALS, if the trials may
        run more than MAX_CONTROL_PERIODS control periods in all ("--trials N: ..."), or if the recorded trials may
        make more than MAX_RECORDED_CALLS planning calls or MAX_SCENE_ROWS rows of scenes.csv
        ("--set recorded_trials: ..."). */
    TrialBatch(std::vector<EvalSetting> settings, std::vector<std::string> planners, int trials, std::uint64_t seed,
               const planners::PlannerRegistry &registry);

    /** \brief The jobs of one shard, in canonical order (setting, planner, trial). */
    std::vector<TrialJob> jobs(const Shard &shard = Shard()) const;

    /** \brief Runs the jobs on `threads` threads; results come back in the jobs' order, each tagged with its
        setting's value. A progress line is written to progress (if not null) as trials finish. Throws the first
        error a trial threw, and stplan::world::InputError ("--jobs N: ...") before any trial when the settings' worlds and
        one per thread would hold more than MAX_WORLD_SAMPLES track samples. */
    std::vector<TrialResult> run(const std::vector<TrialJob> &jobs, int threads, std::ostream *progress) const;

    const std::vector<EvalSetting> &settings() const { return settings_; }
    const std::vector<std::string> &planners() const { return planners_; }
    int trials() const { return trials_; }
    std::uint64_t seed() const { return seed_; }

    /** \brief Checks that every planner can be created with the settings' planner parameters and that the settings'
        worlds and one per thread (of `threads`, at most one per trial) hold at most MAX_WORLD_SAMPLES track samples
        (throws stplan::world::InputError otherwise, "--jobs N: ..." for the latter): call before a long run. */
    void check(int threads = 1) const;

private:
    std::vector<EvalSetting> settings_;
    std::vector<std::string> planners_;
    int trials_;
    std::uint64_t seed_;
    const planners::PlannerRegistry &registry_;
};
}  // namespace stplan::benchmarks
