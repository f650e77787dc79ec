#include "stplan/benchmarks/EvalReport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

#include "TextValues.h"
#include "stplan/world/Exception.h"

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

/** A double as text that reads back to the same double (17 significant digits): runs_detail.csv's per-trial values,
    from which merge recomputes runs.csv and the summaries, so that merged shards print what one run prints (fixed
    decimals there would round a second time, moving a value that lies near a rounding boundary). */
std::string exactNumber(double value)
{
    if (!std::isfinite(value))
        return number(value);
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), "%.17g", value);
    return buffer;
}

double mean(const std::vector<double> &values)
{
    return values.empty() ? 0.0 : std::accumulate(values.begin(), values.end(), 0.0) / values.size();
}

/** Whether any trial carries the ceiling's answer: then the files get its columns. */
bool hasCeiling(const std::vector<TrialResult> &trials)
{
    return std::any_of(trials.begin(), trials.end(), [](const TrialResult &t) { return t.feasible >= 0; });
}

bool hasCeiling(const std::vector<SummaryRow> &rows)
{
    return std::any_of(rows.begin(), rows.end(), [](const SummaryRow &r) { return !std::isnan(r.feasibleRate); });
}

/** A trial's feasible field: 1, 0, or empty when not computed. */
std::string feasibleText(int feasible)
{
    return feasible < 0 ? std::string() : std::to_string(feasible);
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

namespace
{
/** The row's count of the trials that ended with this outcome. */
int &outcomeCount(SummaryRow &row, Outcome outcome)
{
    switch (outcome)
    {
        case Outcome::GOAL:
            return row.goals;
        case Outcome::COLLISION:
            return row.collisions;
        case Outcome::TIMEOUT:
            return row.timeouts;
        case Outcome::PLANNER_FAILURE:
            break;
    }
    return row.plannerFailures;
}

/** The summary of one group of trials (one swept value, planner and scenario). */
SummaryRow summariseGroup(const std::tuple<std::string, std::string, std::string> &key,
                          const std::vector<const TrialResult *> &group)
{
    SummaryRow row;
    row.sweepValue = std::get<0>(key);
    row.planner = std::get<1>(key);
    row.scenario = std::get<2>(key);
    row.trials = static_cast<int>(group.size());
    std::vector<double> planMs, frontMs, backMs, timeCosts;
    int successes = 0;
    int misses = 0;
    int feasible = 0;
    int ceilings = 0;
    double acceleration = 0.0;
    for (const auto *trial : group)
    {
        successes += trial->success ? 1 : 0;
        timeCosts.push_back(trial->timeCost);
        planMs.insert(planMs.end(), trial->planMs.begin(), trial->planMs.end());
        frontMs.insert(frontMs.end(), trial->frontMs.begin(), trial->frontMs.end());
        backMs.insert(backMs.end(), trial->backMs.begin(), trial->backMs.end());
        misses += trial->deadlineMisses;
        if (trial->success)
            acceleration += trial->meanSquaredAcceleration;
        ++outcomeCount(row, trial->outcome);
        if (trial->feasible >= 0)
        {
            ++ceilings;
            feasible += trial->feasible;
        }
    }
    if (ceilings > 0)
        row.feasibleRate = static_cast<double>(feasible) / ceilings;
    row.successRate = static_cast<double>(successes) / row.trials;
    row.meanTimeCost = mean(timeCosts);
    double variance = 0.0;
    for (const double c : timeCosts)
        variance += (c - row.meanTimeCost) * (c - row.meanTimeCost);
    variance = timeCosts.size() > 1 ? variance / (timeCosts.size() - 1) : 0.0;
    row.timeCostHalfWidth = 1.96 * std::sqrt(variance / timeCosts.size());
    std::tie(row.successLow, row.successHigh) = EvalReport::wilsonInterval(successes, row.trials);
    row.meanPlanMs = mean(planMs);
    row.p95PlanMs = EvalReport::quantile(planMs, 0.95);
    row.meanFrontMs = mean(frontMs);
    row.meanBackMs = mean(backMs);
    row.meanSquaredAcceleration = successes > 0 ? acceleration / successes : 0.0;
    row.deadlineMissRate = planMs.empty() ? 0.0 : static_cast<double>(misses) / planMs.size();
    return row;
}
}  // namespace

std::vector<SummaryRow> EvalReport::summarise(const std::vector<TrialResult> &trials)
{
    using Key = std::tuple<std::string, std::string, std::string>;
    std::vector<Key> order;
    std::map<Key, std::vector<const TrialResult *>> groups;
    for (const auto &trial : trials)
    {
        const Key key{trial.sweepValue, trial.planner, trial.scenario};
        if (groups.find(key) == groups.end())
            order.push_back(key);
        groups[key].push_back(&trial);
    }
    std::vector<SummaryRow> rows;
    for (const auto &key : order)
        rows.push_back(summariseGroup(key, groups[key]));
    return rows;
}

void EvalReport::writeRuns(std::ostream &out, const std::vector<TrialResult> &trials, const std::string &parameter)
{
    if (!parameter.empty())
        out << parameter << ',';
    const bool ceiling = hasCeiling(trials);
    out << "planner,scenario,trial,seed,start_time,success,outcome,time_cost,path_length,min_clearance,"
           "mean_sq_accel,mean_plan_ms,p95_plan_ms,mean_front_ms,mean_back_ms"
        << (ceiling ? ",feasible\n" : "\n");
    for (const auto &r : trials)
    {
        if (!parameter.empty())
            out << r.sweepValue << ',';
        out << r.planner << ',' << r.scenario << ',' << r.trial << ',' << r.seed << ',' << number(r.startTime) << ','
            << (r.success ? 1 : 0) << ',' << outcomeName(r.outcome) << ',' << number(r.timeCost) << ','
            << number(r.pathLength) << ',' << number(r.minClearance) << ',' << number(r.meanSquaredAcceleration) << ','
            << number(mean(r.planMs), 4) << ',' << number(quantile(r.planMs, 0.95), 4) << ','
            << number(mean(r.frontMs), 4) << ',' << number(mean(r.backMs), 4);
        if (ceiling)
            out << ',' << feasibleText(r.feasible);
        out << '\n';
    }
}

void EvalReport::writeSummary(std::ostream &out, const std::vector<SummaryRow> &rows, const std::string &parameter)
{
    if (!parameter.empty())
        out << parameter << ',';
    const bool ceiling = hasCeiling(rows);
    out << "planner,scenario,trials,success_rate,mean_time_cost,mean_plan_ms,p95_plan_ms"
        << (ceiling ? ",feasible_rate\n" : "\n");
    for (const auto &row : rows)
    {
        out << (parameter.empty() ? "" : row.sweepValue + ",") << row.planner << ',' << row.scenario << ','
            << row.trials << ',' << number(row.successRate) << ',' << number(row.meanTimeCost) << ','
            << number(row.meanPlanMs, 4) << ',' << number(row.p95PlanMs, 4);
        if (ceiling)
            out << ',' << number(row.feasibleRate);
        out << '\n';
    }
}

void EvalReport::printTable(std::ostream &out, const std::vector<SummaryRow> &rows)
{
    const bool swept = std::any_of(rows.begin(), rows.end(), [](const SummaryRow &r) { return !r.sweepValue.empty(); });
    // The value column is as wide as its longest value (a sequence name), at least 10 characters.
    std::size_t width = 10;
    for (const auto &row : rows)
        width = std::max(width, row.sweepValue.size());
    const auto valueColumn = [&](const std::string &text)
    { return swept ? text + std::string(width + 1 - text.size(), ' ') : std::string(); };
    const bool ceiling = hasCeiling(rows);
    char line[320];
    std::snprintf(line, sizeof(line), "%-22s %-16s %7s %9s %17s %12s %12s", "planner", "scenario", "trials", "success",
                  "95% interval", "time_cost_s", "mean_plan_ms");
    out << valueColumn("value") << line << (ceiling ? "  feasible\n" : "\n");
    for (const auto &row : rows)
    {
        std::snprintf(line, sizeof(line), "%-22s %-16s %7d %8.1f%% %7.1f%% - %5.1f%% %12.2f %12.3f",
                      row.planner.c_str(), row.scenario.c_str(), row.trials, 100.0 * row.successRate,
                      100.0 * row.successLow, 100.0 * row.successHigh, row.meanTimeCost, row.meanPlanMs);
        out << valueColumn(row.sweepValue) << line;
        if (ceiling)
        {
            std::snprintf(line, sizeof(line), " %8.1f%%", 100.0 * row.feasibleRate);
            out << line;
        }
        out << '\n';
    }
}
}  // namespace stplan::benchmarks

namespace stplan::benchmarks
{
namespace
{
std::string joinNumbers(const std::vector<double> &values)
{
    std::string text;
    for (const double v : values)
        text += (text.empty() ? "" : " ") + number(v, 4);
    return text;
}

std::vector<std::string> splitCsvLine(const std::string &line)
{
    std::vector<std::string> fields = detail::splitFields(line, ',');
    if (!line.empty() && line.back() == ',')
        fields.emplace_back();
    return fields;
}

const char *DETAIL_HEADER =
    "setting_index,planner_index,sweep_value,planner,scenario,trial,seed,start_time,success,outcome,time_cost,"
    "path_length,min_clearance,mean_sq_accel,deadline_misses,plan_ms,front_ms,back_ms";
}  // namespace

std::pair<double, double> EvalReport::wilsonInterval(int successes, int n)
{
    if (n <= 0)
        return {0.0, 1.0};
    const double z = 1.96;
    const double p = static_cast<double>(successes) / n;
    const double denominator = 1.0 + z * z / n;
    const double centre = (p + z * z / (2.0 * n)) / denominator;
    const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denominator;
    return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

void EvalReport::writeSummaryFull(std::ostream &out, const std::vector<SummaryRow> &rows, const std::string &parameter)
{
    const bool ceiling = hasCeiling(rows);
    out << (parameter.empty() ? "" : parameter + ",")
        << "planner,scenario,trials,success_rate,success_low,success_high,mean_time_cost,time_cost_half_width,"
           "mean_plan_ms,p95_plan_ms,mean_front_ms,mean_back_ms,mean_sq_accel_success,deadline_miss_rate,goals,"
           "collisions,timeouts,planner_failures"
        << (ceiling ? ",feasible_rate\n" : "\n");
    for (const auto &row : rows)
    {
        out << (parameter.empty() ? "" : row.sweepValue + ",") << row.planner << ',' << row.scenario << ','
            << row.trials << ',' << number(row.successRate) << ',' << number(row.successLow) << ','
            << number(row.successHigh) << ',' << number(row.meanTimeCost) << ',' << number(row.timeCostHalfWidth) << ','
            << number(row.meanPlanMs, 4) << ',' << number(row.p95PlanMs, 4) << ',' << number(row.meanFrontMs, 4) << ','
            << number(row.meanBackMs, 4) << ',' << number(row.meanSquaredAcceleration) << ','
            << number(row.deadlineMissRate) << ',' << row.goals << ',' << row.collisions << ',' << row.timeouts << ','
            << row.plannerFailures;
        if (ceiling)
            out << ',' << number(row.feasibleRate);
        out << '\n';
    }
}

void EvalReport::writeRunsDetail(std::ostream &out, const std::vector<TrialResult> &trials,
                                 const std::vector<std::pair<std::size_t, std::size_t>> &positions)
{
    const bool ceiling = hasCeiling(trials);
    out << DETAIL_HEADER << (ceiling ? ",feasible\n" : "\n");
    for (std::size_t i = 0; i < trials.size(); ++i)
    {
        const auto &r = trials[i];
        out << positions.at(i).first << ',' << positions.at(i).second << ',' << r.sweepValue << ',' << r.planner << ','
            << r.scenario << ',' << r.trial << ',' << r.seed << ',' << exactNumber(r.startTime) << ','
            << (r.success ? 1 : 0) << ',' << outcomeName(r.outcome) << ',' << exactNumber(r.timeCost) << ','
            << exactNumber(r.pathLength) << ',' << exactNumber(r.minClearance) << ','
            << exactNumber(r.meanSquaredAcceleration) << ',' << r.deadlineMisses << ',' << joinNumbers(r.planMs) << ','
            << joinNumbers(r.frontMs) << ',' << joinNumbers(r.backMs);
        if (ceiling)
            out << ',' << feasibleText(r.feasible);
        out << '\n';
    }
}

namespace
{
/** The outcome outcomeName() writes as name; throws stplan::world::InputError at `where` for any other. */
Outcome outcomeFromName(const std::string &name, const std::string &where)
{
    for (const Outcome outcome : {Outcome::GOAL, Outcome::COLLISION, Outcome::TIMEOUT, Outcome::PLANNER_FAILURE})
        if (name == outcomeName(outcome))
            return outcome;
    throw world::InputError(where + "unknown outcome " + name);
}

/** The numbers of a space-separated list (joinNumbers' format); std::stod throws for a bad one. */
std::vector<double> numberList(const std::string &text)
{
    std::vector<double> values;
    std::stringstream stream(text);
    std::string item;
    while (stream >> item)
        values.push_back(std::stod(item));
    return values;
}
}  // namespace

std::vector<TrialResult> EvalReport::readRunsDetail(std::istream &in, const std::string &name,
                                                    std::vector<std::pair<std::size_t, std::size_t>> *positions)
{
    std::string line;
    const std::string ceilingHeader = std::string(DETAIL_HEADER) + ",feasible";
    if (!std::getline(in, line) || (line != DETAIL_HEADER && line != ceilingHeader))
        throw world::InputError(name + ":1: not a runs_detail.csv (unexpected header)");
    const bool ceiling = line == ceilingHeader;
    const std::size_t fieldCount = ceiling ? 19 : 18;
    std::vector<TrialResult> trials;
    int lineNumber = 1;
    while (std::getline(in, line))
    {
        ++lineNumber;
        if (line.empty())
            continue;
        const auto fields = splitCsvLine(line);
        const std::string where = name + ":" + std::to_string(lineNumber) + ": ";
        if (fields.size() != fieldCount)
            throw world::InputError(where + "expected " + std::to_string(fieldCount) + " fields, found " +
                                    std::to_string(fields.size()));
        try
        {
            TrialResult r;
            constexpr long long MAX_INDEX = std::numeric_limits<int>::max();
            const auto setting =
                static_cast<std::size_t>(detail::parseInteger(fields[0], where + "setting_index", 0, MAX_INDEX));
            const auto planner =
                static_cast<std::size_t>(detail::parseInteger(fields[1], where + "planner_index", 0, MAX_INDEX));
            r.sweepValue = fields[2];
            r.planner = fields[3];
            r.scenario = fields[4];
            r.trial = static_cast<int>(detail::parseInteger(fields[5], where + "trial", 0, MAX_INDEX));
            r.seed = std::stoull(fields[6]);
            r.startTime = std::stod(fields[7]);
            r.success = fields[8] == "1";
            r.outcome = outcomeFromName(fields[9], where);
            r.timeCost = std::stod(fields[10]);
            r.pathLength = std::stod(fields[11]);
            r.minClearance = std::stod(fields[12]);
            r.meanSquaredAcceleration = std::stod(fields[13]);
            r.deadlineMisses =
                static_cast<int>(detail::parseInteger(fields[14], where + "deadline_misses", 0, MAX_INDEX));
            r.planMs = numberList(fields[15]);
            r.frontMs = numberList(fields[16]);
            r.backMs = numberList(fields[17]);
            if (ceiling && !fields[18].empty())
                r.feasible = static_cast<int>(detail::parseInteger(fields[18], where + "feasible", 0, 1));
            if (positions)
                positions->emplace_back(setting, planner);
            trials.push_back(std::move(r));
        }
        catch (const world::InputError &)
        {
            throw;
        }
        catch (const std::exception &)
        {
            throw world::InputError(where + "a field is not a number");
        }
    }
    return trials;
}
}  // namespace stplan::benchmarks
