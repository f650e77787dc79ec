#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "stplan/benchmarks/TrialResult.h"

namespace stplan::benchmarks
{
/** \brief One row of summary.csv: a planner on a scenario. */
struct SummaryRow
{
    std::string planner;
    std::string scenario;
    int trials{0};
    double successRate{0.0};
    double meanTimeCost{0.0};
    double meanPlanMs{0.0};
    double p95PlanMs{0.0};
};

/** \brief Writes and summarises closed-loop results in the command-line contract's formats (DESIGN.md Section 8).
    Numbers are written with fixed precision so that the same results give the same bytes. */
class EvalReport
{
public:
    /** \brief Rows in the order of the trials given, grouped by (planner, scenario) in order of first appearance. */
    static std::vector<SummaryRow> summarise(const std::vector<TrialResult> &trials);

    static void writeRuns(std::ostream &out, const std::vector<TrialResult> &trials);
    static void writeSummary(std::ostream &out, const std::vector<SummaryRow> &rows);
    /** \brief The executed paths: planner, scenario, trial, t, x, y. */
    static void writeTrajectories(std::ostream &out, const std::vector<TrialResult> &trials);
    /** \brief A fixed-width table for the terminal. */
    static void printTable(std::ostream &out, const std::vector<SummaryRow> &rows);

    /** \brief The q-quantile (0..1) of the values, by linear interpolation; 0 for none. */
    static double quantile(std::vector<double> values, double q);
};
}  // namespace stplan::benchmarks
