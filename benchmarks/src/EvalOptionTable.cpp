#include "stplan/benchmarks/EvalOptionTable.h"

#include <ompl/util/String.h>

#include <cmath>

#include "TextValues.h"
#include "stplan/world/Exception.h"

namespace stplan::benchmarks
{
namespace
{
using Range = EvalOptionTable::Range;
using NumberField = EvalOptionTable::NumberField;
using FlagField = EvalOptionTable::FlagField;

const std::string PLANNER_PREFIX = "planner.";

void requireInRange(const char *key, double value, const NumberField &field)
{
    const double minimum = field.range == Range::POSITIVE ? field.minimum : 0.0;
    if (std::isfinite(value) && value >= minimum && value <= field.maximum &&
        (!field.whole || std::floor(value) == value))
        return;
    throw world::InputError(std::string("--set ") + key + ": must be a " + (field.whole ? "whole " : "") +
                            "number in [" + detail::numberText(minimum) + ", " + detail::numberText(field.maximum) +
                            "] " + field.unit + ", got " + detail::numberText(value));
}
}  // namespace

const std::vector<EvalOptionTable::Row> &EvalOptionTable::rows()
{
    static const std::vector<Row> table = {
        {"control_period", NumberField{&EvalOptions::controlPeriod, Range::POSITIVE, 1e-3, 3600.0, "s"}, false},
        {"max_time", NumberField{&EvalOptions::maxTime, Range::POSITIVE, 1e-3, 86400.0, "s"}, true},
        {"goal_tolerance", NumberField{&EvalOptions::goalTolerance, Range::NON_NEGATIVE, 0.0, 1000.0, "m"}, false},
        {"time_limit", NumberField{&EvalOptions::timeLimit, Range::POSITIVE, 1e-3, 3600.0, "s"}, false},
        {"horizon", NumberField{&EvalOptions::horizon, Range::POSITIVE, 1e-3, 86400.0, "s"}, false},
        {"oracle", FlagField{&EvalOptions::oracle}, false},
        {"realtime", FlagField{&EvalOptions::realtime}, true},
        {"safety_margin", NumberField{&EvalOptions::safetyMargin, Range::NON_NEGATIVE, 0.0, 100.0, "m"}, true},
        {"planned_velocity", FlagField{&EvalOptions::plannedVelocity}, true},
        {"recorded_trials",
         NumberField{&EvalOptions::recordedTrials, Range::NON_NEGATIVE, 0.0, 1e9, "trials", /*whole=*/true}, true},
        {"ceiling", FlagField{&EvalOptions::ceiling}, true},
    };
    return table;
}

bool EvalOptionTable::set(const std::string &key, const std::string &value, EvalOptions &options)
{
    const std::string option = "--set " + key;
    if (key.rfind(PLANNER_PREFIX, 0) == 0)
    {
        if (key.size() == PLANNER_PREFIX.size())
            throw world::InputError(option + ": needs a parameter name after planner.");
        options.plannerParameters[key.substr(PLANNER_PREFIX.size())] = value;
        return true;
    }
    for (const auto &row : rows())
    {
        if (key != row.key)
            continue;
        if (const auto *number = std::get_if<NumberField>(&row.field))
        {
            const double parsed = detail::parseNumber(value, option);
            requireInRange(row.key, parsed, *number);
            options.*(number->member) = parsed;
        }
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
                requireInRange(row.key, options.*(number->member), *number);
    const double periods = options.maxTime / options.controlPeriod;
    if (periods > MAX_CONTROL_PERIODS)
        throw world::InputError("--set max_time: max_time / control_period is " + detail::numberText(periods) +
                         " control periods per trial, more than " + detail::numberText(MAX_CONTROL_PERIODS));
    if (options.ceiling && options.maxTime > MAX_CEILING_TIME)
        throw world::InputError("--set ceiling: needs max_time <= " + detail::numberText(MAX_CEILING_TIME) +
                         " s (the longest window of the ceiling's lattice search), got " +
                         detail::numberText(options.maxTime));
}

void EvalOptionTable::checkRange(const std::string &key, double value)
{
    for (const auto &row : rows())
        if (const auto *number = std::get_if<NumberField>(&row.field); number && key == row.key)
            return requireInRange(row.key, value, *number);
    throw world::Exception("EvalOptionTable: " + key + " is not a numeric setting");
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
