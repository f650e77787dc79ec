#include "stplan/benchmarks/TrialBatch.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

#include "stplan/benchmarks/ClosedLoopRunner.h"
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
                                " settings x " + std::to_string(planners_.size()) + " planners x " +
                                std::to_string(trials_) + " trials is more than " + std::to_string(MAX_TRIALS) +
                                " trials in one batch");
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

void TrialBatch::check() const
{
    for (const auto &setting : settings_)
    {
        const ClosedLoopRunner runner(setting.scenario, registry_, setting.options);
        for (const auto &planner : planners_)
            runner.checkPlanner(planner);
    }
}

std::vector<TrialResult> TrialBatch::run(const std::vector<TrialJob> &jobs, int threads, std::ostream *progress) const
{
    std::vector<TrialResult> results(jobs.size());
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> done{0};
    std::mutex mutex;
    std::exception_ptr error;
    // The ceiling of each (setting, trial), shared by the planners that run it: -1 while not known.
    std::map<std::pair<std::size_t, int>, int> ceilings;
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
                if (progress)
                {
                    const std::lock_guard<std::mutex> lock(mutex);
                    *progress << "\r" << (setting.value.empty() ? "" : setting.value + " ") << planners_[job.planner]
                              << " on " << setting.scenario.name << ": " << finished << "/" << jobs.size()
                              << " trials done (" << outcomeName(results[i].outcome) << ")        " << std::flush;
                }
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
    if (progress)
        *progress << '\n';
    if (error)
        std::rethrow_exception(error);
    return results;
}
}  // namespace stplan::benchmarks
