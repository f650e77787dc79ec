#pragma once

#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "stplan/benchmarks/TrialResult.h"

namespace stplan::benchmarks
{
/** \brief One row of summary.csv: a planner on a scenario. */
struct SummaryRow
{
    /** The swept parameter's value (empty outside a sweep). */
    std::string sweepValue;
    std::string planner;
    std::string scenario;
    int trials{0};
    double successRate{0.0};
    double meanTimeCost{0.0};
    double meanPlanMs{0.0};
    double p95PlanMs{0.0};
    /** Wilson score 95 % interval of the success rate. */
    double successLow{0.0};
    double successHigh{0.0};
    /** Half-width of the normal 95 % interval of the mean time cost, s. */
    double timeCostHalfWidth{0.0};
    double meanFrontMs{0.0};
    double meanBackMs{0.0};
    /** Mean over successful trials of their mean squared acceleration (0 when none succeeded), m^2/s^4. */
    double meanSquaredAcceleration{0.0};
    /** Fraction of planning calls that missed the control period under the realtime option. */
    double deadlineMissRate{0.0};
    /** Number of trials per outcome. */
    int goals{0};
    int collisions{0};
    int timeouts{0};
    int plannerFailures{0};
    /** With the ceiling setting, the fraction of the trials found feasible; NaN when not computed. */
    double feasibleRate{std::numeric_limits<double>::quiet_NaN()};
};

/** \brief Writes and summarises closed-loop results in the command-line contract's formats (docs/DESIGN.md Section 8).
    Numbers are written with fixed precision so that the same results give the same bytes. */
class EvalReport
{
public:
    /** \brief Rows in the order of the trials given, grouped by (planner, scenario) in order of first appearance. */
    static std::vector<SummaryRow> summarise(const std::vector<TrialResult> &trials);

    /** \brief runs.csv: the contract's columns, led by a column named parameter when it is not empty. */
    static void writeRuns(std::ostream &out, const std::vector<TrialResult> &trials, const std::string &parameter = "");
    /** \brief summary.csv: the contract's columns, led by a column named parameter when it is not empty. */
    static void writeSummary(std::ostream &out, const std::vector<SummaryRow> &rows, const std::string &parameter = "");
    /** \brief summary_full.csv: every SummaryRow field, with intervals and outcome counts. */
    static void writeSummaryFull(std::ostream &out, const std::vector<SummaryRow> &rows,
                                 const std::string &parameter = "");
    /** \brief runs_detail.csv: every TrialResult field but the executed path, including each planning call's
        times, so that shards can be merged exactly (readRunsDetail). Each row also carries its job's position in
        the batch (setting and planner index). */
    static void writeRunsDetail(std::ostream &out, const std::vector<TrialResult> &trials,
                                const std::vector<std::pair<std::size_t, std::size_t>> &positions);
    /** \brief Reads runs_detail.csv; throws stplan::world::InputError naming the file and line on bad input. */
    static std::vector<TrialResult> readRunsDetail(std::istream &in, const std::string &name,
                                                   std::vector<std::pair<std::size_t, std::size_t>> *positions);
    /** \brief The Wilson score interval (z = 1.96) of successes out of n. */
    static std::pair<double, double> wilsonInterval(int successes, int n);
    /** \brief A fixed-width table for the terminal. */
    static void printTable(std::ostream &out, const std::vector<SummaryRow> &rows);

    /** \brief The q-quantile (0..1) of the values, by linear interpolation; 0 for none. */
    static double quantile(std::vector<double> values, double q);
};
}  // namespace stplan::benchmarks
