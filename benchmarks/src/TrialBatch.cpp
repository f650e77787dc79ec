#include "stplan/benchmarks/TrialBatch.h"

#include <algorithm>
#include <cmath>
#include <atomic>
#include <exception>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "ProgressLine.h"
#include "stplan/benchmarks/ClosedLoopRunner.h"
#include "stplan/benchmarks/EvalOptionTable.h"
#include "stplan/world/Exception.h"

namespace stplan::benchmarks
{
namespace
{
/** The ceiling of job's trial (1 feasible, 0 not found): taken from ceilings, or computed outside the lock and
    stored (two threads that compute the same trial at once find the same answer). */
int ceilingOf(const ClosedLoopRunner &runner, const TrialJob &job, std::uint64_t seed,
              std::map<std::pair<std::size_t, int>, int> &ceilings, std::mutex &mutex)
{
    const std::pair<std::size_t, int> key{job.setting, job.trial};
    {
        const std::lock_guard<std::mutex> lock(mutex);
        const auto found = ceilings.find(key);
        if (found != ceilings.end())
            return found->second;
    }
    const int feasible = runner.isFeasible(job.trial, seed) ? 1 : 0;
    const std::lock_guard<std::mutex> lock(mutex);
    ceilings.emplace(key, feasible);
    return feasible;
}

/** Control periods a trial of the setting may run (the per-trial cap of EvalOptionTable::check keeps it finite). */
double periodsPerTrial(const EvalSetting &setting)
{
    return std::ceil(setting.options.maxTime / setting.options.controlPeriod - 1e-9);
}

/** The trials of the setting whose plans and scenes are recorded. */
double recordedTrials(const EvalSetting &setting, int trials)
{
    return std::min(setting.options.recordedTrials, static_cast<double>(trials));
}

/** Throws stplan::world::InputError when the batch would expand beyond what its files and memory may hold: control periods
    in all (each keeps an executed state and a planning time), plans.csv's recorded planning calls and scenes.csv's
    rows (every track of a recorded trial every 0.2 s). */
void checkExpansion(const std::vector<EvalSetting> &settings, std::size_t planners, int trials)
{
    double periods = 0.0;
    double recordedCalls = 0.0;
    double sceneRows = 0.0;
    for (const EvalSetting &setting : settings)
    {
        EvalOptionTable::check(setting.options);  // each trial's own bounds first
        periods += static_cast<double>(planners) * trials * periodsPerTrial(setting);
        recordedCalls += static_cast<double>(planners) * recordedTrials(setting, trials) * periodsPerTrial(setting);
        sceneRows += recordedTrials(setting, trials) * static_cast<double>(setting.scenario.world.groundTruth().size()) *
                     (std::floor(setting.options.maxTime / 0.2 + 1e-9) + 1.0);
    }
    const auto count = [](double value) { return std::to_string(static_cast<long long>(value)); };
    if (periods > TrialBatch::MAX_CONTROL_PERIODS)
        throw world::InputError("--trials " + std::to_string(trials) + ": the batch's trials may run " + count(periods) +
                         " control periods (trials x max_time / control_period), more than " +
                         count(TrialBatch::MAX_CONTROL_PERIODS));
    if (recordedCalls > TrialBatch::MAX_RECORDED_CALLS)
        throw world::InputError("--set recorded_trials: the recorded trials may make " + count(recordedCalls) +
                         " planning calls for plans.csv, more than " + count(TrialBatch::MAX_RECORDED_CALLS));
    if (sceneRows > TrialBatch::MAX_SCENE_ROWS)
        throw world::InputError("--set recorded_trials: the recorded trials' obstacles would be " + count(sceneRows) +
                         " rows of scenes.csv, more than " + count(TrialBatch::MAX_SCENE_ROWS));
}

/** Throws stplan::world::InputError when the settings' worlds and one world per thread would hold more than
    TrialBatch::MAX_WORLD_SAMPLES track samples at once. */
void checkWorldMemory(const std::vector<EvalSetting> &settings, int threads)
{
    std::size_t largest = 0;
    double held = 0.0;
    for (const EvalSetting &setting : settings)
    {
        std::size_t samples = 0;
        for (const auto &track : setting.scenario.world.groundTruth().tracks())
            samples += track.times().size();
        largest = std::max(largest, samples);
        held += static_cast<double>(samples);
    }
    held += static_cast<double>(threads) * static_cast<double>(largest);
    if (held > TrialBatch::MAX_WORLD_SAMPLES)
        throw world::InputError("--jobs " + std::to_string(threads) + ": the settings' worlds and one per thread would hold " +
                         std::to_string(static_cast<long long>(held)) + " track samples at once, more than " +
                         std::to_string(static_cast<long long>(TrialBatch::MAX_WORLD_SAMPLES)));
}
}  // namespace

TrialBatch::TrialBatch(std::vector<EvalSetting> settings, std::vector<std::string> planners, int trials,
                       std::uint64_t seed, const planners::PlannerRegistry &registry)
    : settings_(std::move(settings)), planners_(std::move(planners)), trials_(trials), seed_(seed), registry_(registry)
{
    if (settings_.empty() || planners_.empty() || trials_ < 1)
        throw world::Exception("TrialBatch: needs at least one setting, one planner and one trial");
    const double trialCount = static_cast<double>(settings_.size()) * static_cast<double>(planners_.size()) * trials_;
    if (trialCount > MAX_TRIALS)
        throw world::InputError("--trials " + std::to_string(trials_) + ": " + std::to_string(settings_.size()) +
                         " settings x " + std::to_string(planners_.size()) + " planners x " + std::to_string(trials_) +
                         " trials is more than " + std::to_string(MAX_TRIALS) + " trials in one batch");
    checkExpansion(settings_, planners_.size(), trials_);
}

std::vector<TrialJob> TrialBatch::jobs(const Shard &shard) const
{
    if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count)
        throw world::InputError("--shard: the index must be in [0, count)");
    std::vector<TrialJob> jobs;
    std::size_t k = 0;
    for (std::size_t s = 0; s < settings_.size(); ++s)
        for (std::size_t p = 0; p < planners_.size(); ++p)
            for (int trial = 0; trial < trials_; ++trial, ++k)
                if (static_cast<int>(k % static_cast<std::size_t>(shard.count)) == shard.index)
                    jobs.push_back({s, p, trial});
    return jobs;
}

void TrialBatch::check(int threads) const
{
    const double trials = static_cast<double>(settings_.size() * planners_.size()) * trials_;
    checkWorldMemory(settings_, static_cast<int>(std::clamp(static_cast<double>(threads), 1.0, trials)));
    for (const auto &setting : settings_)
    {
        const ClosedLoopRunner runner(setting.scenario, registry_, setting.options);
        for (const auto &planner : planners_)
            runner.checkPlanner(planner);
    }
}

std::vector<TrialResult> TrialBatch::run(const std::vector<TrialJob> &jobs, int threads, std::ostream *progress) const
{
    checkWorldMemory(settings_, std::max(1, std::min<int>(threads, static_cast<int>(jobs.size()))));
    std::vector<TrialResult> results(jobs.size());
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> done{0};
    std::mutex mutex;
    std::exception_ptr error;
    // The ceiling of each (setting, trial), shared by the planners that run it: -1 while not known.
    std::map<std::pair<std::size_t, int>, int> ceilings;
    // Only standard error can be a terminal among the streams a caller passes.
    detail::ProgressLine line(progress, progress == &std::cerr && detail::stderrIsTerminal());
    const auto worker = [&]()
    {
        for (std::size_t i = next++; i < jobs.size(); i = next++)
        {
            try
            {
                const TrialJob &job = jobs[i];
                const EvalSetting &setting = settings_[job.setting];
                const ClosedLoopRunner runner(setting.scenario, registry_, setting.options);
                results[i] = runner.runTrial(planners_[job.planner], job.trial, seed_);
                results[i].sweepValue = setting.value;
                if (setting.options.ceiling)
                    results[i].feasible = ceilingOf(runner, job, seed_, ceilings, mutex);
                const std::size_t finished = ++done;
                const std::lock_guard<std::mutex> lock(mutex);
                line.update((setting.value.empty() ? "" : setting.value + " ") + planners_[job.planner] + " on " +
                                setting.scenario.name + ": " + std::to_string(finished) + "/" +
                                std::to_string(jobs.size()) + " trials done (" + outcomeName(results[i].outcome) +
                                ")",
                            finished == jobs.size());
            }
            catch (...)
            {
                const std::lock_guard<std::mutex> lock(mutex);
                if (!error)
                    error = std::current_exception();
                next = jobs.size();
            }
        }
    };
    const int count = std::max(1, std::min<int>(threads, static_cast<int>(jobs.size())));
    std::vector<std::thread> pool;
    for (int i = 1; i < count; ++i)
        pool.emplace_back(worker);
    worker();
    for (auto &thread : pool)
        thread.join();
    line.finish();
    if (error)
        std::rethrow_exception(error);
    return results;
}
}  // namespace stplan::benchmarks
