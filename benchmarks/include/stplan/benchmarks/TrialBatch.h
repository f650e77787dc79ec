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

    /** \brief Throws stplan::world::InputError if settings x planners x trials is more than MAX_TRIALS. */
    TrialBatch(std::vector<EvalSetting> settings, std::vector<std::string> planners, int trials, std::uint64_t seed,
               const planners::PlannerRegistry &registry);

    /** \brief The jobs of one shard, in canonical order (setting, planner, trial). */
    std::vector<TrialJob> jobs(const Shard &shard = Shard()) const;

    /** \brief Runs the jobs on `threads` threads; results come back in the jobs' order, each tagged with its
        setting's value. A progress line is written to progress (if not null) as trials finish. Throws the first
        error a trial threw. */
    std::vector<TrialResult> run(const std::vector<TrialJob> &jobs, int threads, std::ostream *progress) const;

    const std::vector<EvalSetting> &settings() const { return settings_; }
    const std::vector<std::string> &planners() const { return planners_; }
    int trials() const { return trials_; }
    std::uint64_t seed() const { return seed_; }

    /** \brief Checks that every planner can be created with the settings' planner parameters (throws
        stplan::world::InputError otherwise): call before a long run. */
    void check() const;

private:
    std::vector<EvalSetting> settings_;
    std::vector<std::string> planners_;
    int trials_;
    std::uint64_t seed_;
    const planners::PlannerRegistry &registry_;
};
}  // namespace stplan::benchmarks
