#pragma once

#include <string>
#include <variant>
#include <vector>

#include "stplan/benchmarks/EvalOptions.h"

namespace stplan::benchmarks
{
/** \brief The closed-loop settings (EvalOptions), one row each: the key of `--set key=value`, the field it sets
    with the values it accepts, and whether only the closed loop uses it. The one place a setting is defined:
    `--set` parsing, the key list of `stplan --help`, the range checks of ClosedLoopRunner (and of BenchmarkRunner
    for the settings it shares), the settings `stplan bench` rejects and the lines of batch.info all read it.

    The planner parameters (`--set planner.NAME=VALUE`, EvalOptions::plannerParameters) are the one field without a
    row: their names are the planners' declareParam names. */
class EvalOptionTable
{
public:
    /** \brief The kind of lower bound of a numeric setting (a finite number in any case). */
    enum class Range
    {
        /** At least NumberField::minimum, which is above 0. */
        POSITIVE,
        /** At least 0. */
        NON_NEGATIVE
    };

    /** \brief A numeric field and its range: [minimum, maximum] for a POSITIVE one, [0, maximum] for a
        NON_NEGATIVE one (DESIGN.md Section 8.2 lists them). */
    struct NumberField
    {
        double EvalOptions::*member;
        Range range;
        /** The smallest value of a POSITIVE setting (unused for a NON_NEGATIVE one). */
        double minimum;
        /** The largest value. */
        double maximum;
        /** The unit, for the messages: "s", "m" or "trials". */
        const char *unit;
        /** Only whole numbers are accepted (a count). */
        bool whole{false};
    };

    /** \brief A flag, written true, 1, yes or false, 0, no. */
    struct FlagField
    {
        bool EvalOptions::*member;
    };

    /** \brief One setting. */
    struct Row
    {
        /** The key in `--set key=value` and in batch.info. */
        const char *key;
        std::variant<NumberField, FlagField> field;
        /** Only the closed loop uses it: `stplan bench` (one-shot queries) rejects it. */
        bool closedLoopOnly;
    };

    /** \brief The rows in the order `stplan --help` lists them and batch.info records them. */
    static const std::vector<Row> &rows();

    /** \brief Sets `key` (a row's key or planner.NAME) to `value` in options and returns true; returns false for any
        other key (a scenario's). Throws stplan::world::InputError naming `--set key` for a value that does not parse or
       is outside the row's range. */
    static bool set(const std::string &key, const std::string &value, EvalOptions &options);

    /** \brief Throws stplan::world::InputError ("--set key: must be a number in [0.001, 3600] s, got 0", ...) for the first
        setting out of its range: the positive settings first, then the non-negative ones, each in the table's
        order; then if max_time / control_period is more than MAX_CONTROL_PERIODS, and if the ceiling is on with
        max_time above MAX_CEILING_TIME. */
    static void check(const EvalOptions &options);

    /** \brief The most control periods one trial may have (max_time / control_period): what one trial may expand
        to. */
    static constexpr double MAX_CONTROL_PERIODS = 1e6;

    /** \brief The longest max_time (s) with which ceiling=true may search a trial: the ceiling's SIPP window. */
    static constexpr double MAX_CEILING_TIME = 3600.0;

    /** \brief Throws stplan::world::InputError as check() does if `value` is outside the range of the numeric setting
        `key` (for a runner whose options repeat an EvalOptions setting under another name). */
    static void checkRange(const std::string &key, double value);

    /** \brief The settings as batch.info records them: a key=value line per row, in the table's order, then a
        planner.NAME=VALUE line per planner parameter. */
    static std::string record(const EvalOptions &options);
};
}  // namespace stplan::benchmarks
