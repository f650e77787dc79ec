#include "stplan/benchmarks/EvalReport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <string>
#include <utility>

namespace stplan::benchmarks
{
namespace
{
std::string number(double value, int decimals = 6)
{
    if (std::isinf(value))
        return value > 0 ? "inf" : "-inf";
    if (std::isnan(value))
        return "nan";
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
    return buffer;
}

double mean(const std::vector<double> &values)
{
    return values.empty() ? 0.0 : std::accumulate(values.begin(), values.end(), 0.0) / values.size();
}
}  // namespace

double EvalReport::quantile(std::vector<double> values, double q)
{
    if (values.empty())
        return 0.0;
    std::sort(values.begin(), values.end());
    const double position = q * (values.size() - 1);
    const std::size_t below = static_cast<std::size_t>(std::floor(position));
    const std::size_t above = std::min(values.size() - 1, below + 1);
    return values[below] + (position - below) * (values[above] - values[below]);
}

std::vector<SummaryRow> EvalReport::summarise(const std::vector<TrialResult> &trials)
{
    std::vector<std::pair<std::string, std::string>> order;
    std::map<std::pair<std::string, std::string>, std::vector<const TrialResult *>> groups;
    for (const auto &trial : trials)
    {
        const auto key = std::make_pair(trial.planner, trial.scenario);
        if (groups.find(key) == groups.end())
            order.push_back(key);
        groups[key].push_back(&trial);
    }
    std::vector<SummaryRow> rows;
    for (const auto &key : order)
    {
        const auto &group = groups[key];
        SummaryRow row;
        row.planner = key.first;
        row.scenario = key.second;
        row.trials = static_cast<int>(group.size());
        std::vector<double> planMs;
        double successes = 0.0;
        double timeCost = 0.0;
        for (const auto *trial : group)
        {
            successes += trial->success ? 1.0 : 0.0;
            timeCost += trial->timeCost;
            planMs.insert(planMs.end(), trial->planMs.begin(), trial->planMs.end());
        }
        row.successRate = successes / row.trials;
        row.meanTimeCost = timeCost / row.trials;
        row.meanPlanMs = mean(planMs);
        row.p95PlanMs = quantile(planMs, 0.95);
        rows.push_back(row);
    }
    return rows;
}

void EvalReport::writeRuns(std::ostream &out, const std::vector<TrialResult> &trials)
{
    out << "planner,scenario,trial,seed,start_time,success,outcome,time_cost,path_length,min_clearance,"
           "mean_sq_accel,mean_plan_ms,p95_plan_ms,mean_front_ms,mean_back_ms\n";
    for (const auto &r : trials)
        out << r.planner << ',' << r.scenario << ',' << r.trial << ',' << r.seed << ',' << number(r.startTime) << ','
            << (r.success ? 1 : 0) << ',' << outcomeName(r.outcome) << ',' << number(r.timeCost) << ','
            << number(r.pathLength) << ',' << number(r.minClearance) << ',' << number(r.meanSquaredAcceleration) << ','
            << number(mean(r.planMs), 4) << ',' << number(quantile(r.planMs, 0.95), 4) << ','
            << number(mean(r.frontMs), 4) << ',' << number(mean(r.backMs), 4) << '\n';
}

void EvalReport::writeSummary(std::ostream &out, const std::vector<SummaryRow> &rows)
{
    out << "planner,scenario,trials,success_rate,mean_time_cost,mean_plan_ms,p95_plan_ms\n";
    for (const auto &row : rows)
        out << row.planner << ',' << row.scenario << ',' << row.trials << ',' << number(row.successRate) << ','
            << number(row.meanTimeCost) << ',' << number(row.meanPlanMs, 4) << ',' << number(row.p95PlanMs, 4) << '\n';
}

void EvalReport::writeTrajectories(std::ostream &out, const std::vector<TrialResult> &trials)
{
    out << "planner,scenario,trial,t,x,y\n";
    for (const auto &r : trials)
        for (const auto &w : r.executed)
            out << r.planner << ',' << r.scenario << ',' << r.trial << ',' << number(w.z()) << ',' << number(w.x())
                << ',' << number(w.y()) << '\n';
}

void EvalReport::printTable(std::ostream &out, const std::vector<SummaryRow> &rows)
{
    char line[256];
    std::snprintf(line, sizeof(line), "%-22s %-16s %7s %9s %12s %11s %11s\n", "planner", "scenario", "trials",
                  "success", "time_cost_s", "mean_plan_ms", "p95_plan_ms");
    out << line;
    for (const auto &row : rows)
    {
        std::snprintf(line, sizeof(line), "%-22s %-16s %7d %8.1f%% %12.2f %11.3f %11.3f\n", row.planner.c_str(),
                      row.scenario.c_str(), row.trials, 100.0 * row.successRate, row.meanTimeCost, row.meanPlanMs,
                      row.p95PlanMs);
        out << line;
    }
}
}  // namespace stplan::benchmarks
