#pragma once

#include <string>
#include <vector>

#include "stplan/benchmarks/EvalReport.h"
#include "stplan/benchmarks/TrialBatch.h"

namespace stplan::benchmarks
{
/** \brief The files an eval or a sweep writes into its output folder, and their merge across shards.

    - runs.csv, summary.csv: the command-line contract (docs/DESIGN.md Section 8), led by the swept parameter's column
   in a sweep;
    - summary_full.csv: the summary with Wilson 95 % intervals, outcome counts, front/back-end times, deadline
      misses;
    - runs_detail.csv: every trial with each planning call's times and its position in the batch (what merge reads);
    - trajectories.csv: the executed robot paths; scenes.csv: the true obstacle positions during the recorded trials
      (0 to recorded_trials - 1, 0-2 by default) of every setting, every 0.2 s (for the trajectory figures);
      plans.csv: the plan of every planning call of the recorded trials, a line per waypoint, with the call's time and
   whether it was executed (for the animations);
    - batch.info: `parameter=NAME` (the swept parameter, empty for an eval), then the closed-loop settings as
      EvalOptionTable::record writes them (key=value, every row of the table, then planner.NAME=VALUE). They are
      those of the first setting: in a sweep over a closed-loop setting, the swept column holds each row's value.
      Then the batch's identity: batch.seed, batch.trials, batch.planners (comma-separated) and per setting N
      batch.setting.N.value, .scenario (the name) and .description (as the tool prints it). */
class BatchFiles
{
public:
    /** \brief Throws stplan::world::InputError naming --out if `directory` cannot become an output folder (it is a
       file, its parent cannot be created, nothing can be written beside it): what write() needs, checked before a long
        run. Creates the parent folders. */
    static void checkOutput(const std::string &directory);

    /** \brief Writes all files for these results of these jobs; returns the summary rows. The files are written into
        a staging folder beside `directory` (DIR.partial-PID), each one checked, and moved into `directory` when all
        are written: on a failure (world::InputError naming --out) nothing of this batch is left, neither in `directory`
        nor beside it. */
    static std::vector<SummaryRow> write(const std::string &directory, const std::string &parameter,
                                         const TrialBatch &batch, const std::vector<TrialJob> &jobs,
                                         const std::vector<TrialResult> &results);

    /** \brief Merges the folders written by the shards of one batch into `directory`: the files are exactly those
        the unsharded run writes (up to the wall-clock timing columns, which are measured). Returns the summary.
        Throws stplan::world::InputError naming the file and line for a malformed row, a shard whose batch.info differs
        from the first's (another seed, scenario, planner list or setting) and a trial that is not one of the
        batch's; written as write() writes, so that a failed merge leaves nothing. */
    static std::vector<SummaryRow> merge(const std::vector<std::string> &shards, const std::string &directory);
};
}  // namespace stplan::benchmarks
