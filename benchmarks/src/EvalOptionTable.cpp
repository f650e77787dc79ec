#include "stplan/benchmarks/EvalOptionTable.h"

#include <ompl/util/String.h>

#include <cmath>

#include "TextValues.h"
#include "stplan/spaces/Exception.h"

namespace stplan::benchmarks
{
namespace
{
using Range = EvalOptionTable::Range;
using NumberField = EvalOptionTable::NumberField;
using FlagField = EvalOptionTable::FlagField;

const std::string PLANNER_PREFIX = "planner.";

void requireInRange(const char *key, double value, Range range)
{
    if (range == Range::POSITIVE && (!std::isfinite(value) || value <= 0.0))
        throw InputError(std::string("--set ") + key + ": must be a positive number");
    if (range == Range::NON_NEGATIVE && (!std::isfinite(value) || value < 0.0))
        throw InputError(std::string("--set ") + key + ": must be a non-negative number");
}
}  // namespace

const std::vector<EvalOptionTable::Row> &EvalOptionTable::rows()
{
    static const std::vector<Row> table = {
        {"control_period", NumberField{&EvalOptions::controlPeriod, Range::POSITIVE}, false},
        {"max_time", NumberField{&EvalOptions::maxTime, Range::POSITIVE}, true},
        {"goal_tolerance", NumberField{&EvalOptions::goalTolerance, Range::NON_NEGATIVE}, false},
        {"time_limit", NumberField{&EvalOptions::timeLimit, Range::POSITIVE}, false},
        {"horizon", NumberField{&EvalOptions::horizon, Range::POSITIVE}, false},
        {"oracle", FlagField{&EvalOptions::oracle}, false},
        {"realtime", FlagField{&EvalOptions::realtime}, true},
        {"safety_margin", NumberField{&EvalOptions::safetyMargin, Range::NON_NEGATIVE}, true},
    };
    return table;
}

bool EvalOptionTable::set(const std::string &key, const std::string &value, EvalOptions &options)
{
    const std::string option = "--set " + key;
    if (key.rfind(PLANNER_PREFIX, 0) == 0)
    {
        if (key.size() == PLANNER_PREFIX.size())
            throw InputError(option + ": needs a parameter name after planner.");
        options.plannerParameters[key.substr(PLANNER_PREFIX.size())] = value;
        return true;
    }
    for (const auto &row : rows())
    {
        if (key != row.key)
            continue;
        if (const auto *number = std::get_if<NumberField>(&row.field))
            options.*(number->member) = detail::parseNumber(value, option);
        else
            options.*(std::get<FlagField>(row.field).member) = detail::parseBool(value, option);
        return true;
    }
    return false;
}

void EvalOptionTable::check(const EvalOptions &options)
{
    for (const Range range : {Range::POSITIVE, Range::NON_NEGATIVE})
        for (const auto &row : rows())
            if (const auto *number = std::get_if<NumberField>(&row.field); number && number->range == range)
                requireInRange(row.key, options.*(number->member), range);
}

void EvalOptionTable::checkRange(const std::string &key, double value)
{
    for (const auto &row : rows())
        if (const auto *number = std::get_if<NumberField>(&row.field); number && key == row.key)
            return requireInRange(row.key, value, number->range);
    throw Exception("EvalOptionTable: " + key + " is not a numeric setting");
}

std::string EvalOptionTable::record(const EvalOptions &options)
{
    std::string lines;
    for (const auto &row : rows())
    {
        lines += std::string(row.key) + "=";
        if (const auto *number = std::get_if<NumberField>(&row.field))
            lines += ompl::toString(options.*(number->member));
        else
            lines += options.*(std::get<FlagField>(row.field).member) ? "true" : "false";
        lines += '\n';
    }
    for (const auto &[name, value] : options.plannerParameters)
        lines += PLANNER_PREFIX + name + "=" + value + '\n';
    return lines;
}
}  // namespace stplan::benchmarks
