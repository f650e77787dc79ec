#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "ToolRun.h"
#include "stplan/benchmarks/EvalOptionTable.h"
#include "stplan/world/Exception.h"

using stplan::benchmarks::EvalOptions;
using stplan::benchmarks::EvalOptionTable;
using stplan::benchmarks::test::readFile;
using stplan::benchmarks::test::runTool;

namespace
{
/** Converts to any field type: T{AnyField...} compiles for as many initializers as the aggregate T has fields. */
struct AnyField
{
    template <typename T>
    operator T() const;
};

template <typename T, typename... Fields>
constexpr auto initializableWith(int) -> decltype(T{std::declval<Fields>()...}, true)
{
    return true;
}

template <typename T, typename... Fields>
constexpr bool initializableWith(long)
{
    return false;
}

/** The number of fields of the aggregate T. */
template <typename T, typename... Fields>
constexpr std::size_t fieldCount()
{
    if constexpr (initializableWith<T, Fields..., AnyField>(0))
        return fieldCount<T, Fields..., AnyField>();
    else
        return sizeof...(Fields);
}

std::filesystem::path scratch(const std::string &name)
{
    const auto path = std::filesystem::temp_directory_path() / ("stplan_option_table_test_" + name);
    std::filesystem::remove_all(path);
    return path;
}

/** A value of the row's type that no default has. */
std::string valueFor(const EvalOptionTable::Row &row)
{
    const auto *number = std::get_if<EvalOptionTable::NumberField>(&row.field);
    return number == nullptr ? "true" : number->whole ? "4" : "0.25";
}
}  // namespace

TEST(EvalOptionTable, EveryEvalOptionsFieldHasARow)
{
    const auto &rows = EvalOptionTable::rows();
    // The planner parameters are the one field without a row (they are keyed planner.NAME).
    EXPECT_EQ(fieldCount<EvalOptions>(), rows.size() + 1);
    std::set<std::string> keys;
    std::vector<double EvalOptions::*> numbers;
    std::vector<bool EvalOptions::*> flags;
    for (const auto &row : rows)
    {
        keys.insert(row.key);
        if (const auto *number = std::get_if<EvalOptionTable::NumberField>(&row.field))
            numbers.push_back(number->member);
        else
            flags.push_back(std::get<EvalOptionTable::FlagField>(row.field).member);
    }
    EXPECT_EQ(keys.size(), rows.size());
    // No two rows set the same field.
    for (std::size_t i = 0; i < numbers.size(); ++i)
        EXPECT_EQ(std::count(numbers.begin(), numbers.end(), numbers[i]), 1) << i;
    for (std::size_t i = 0; i < flags.size(); ++i)
        EXPECT_EQ(std::count(flags.begin(), flags.end(), flags[i]), 1) << i;
}

TEST(EvalOptionTable, EachKeySetsItsField)
{
    const std::vector<std::pair<std::string, double EvalOptions::*>> numbers = {
        {"control_period", &EvalOptions::controlPeriod},
        {"max_time", &EvalOptions::maxTime},
        {"goal_tolerance", &EvalOptions::goalTolerance},
        {"time_limit", &EvalOptions::timeLimit},
        {"horizon", &EvalOptions::horizon},
        {"safety_margin", &EvalOptions::safetyMargin}};
    {
        // The one whole-number setting.
        EvalOptions options;
        ASSERT_TRUE(EvalOptionTable::set("recorded_trials", "100", options));
        EXPECT_EQ(options.recordedTrials, 100.0);
        EXPECT_THROW(EvalOptionTable::set("recorded_trials", "2.5", options), stplan::world::InputError);
        EXPECT_THROW(EvalOptionTable::set("recorded_trials", "-1", options), stplan::world::InputError);
    }
    for (const auto &[key, member] : numbers)
    {
        EvalOptions options;
        ASSERT_TRUE(EvalOptionTable::set(key, "0.25", options)) << key;
        EXPECT_EQ(options.*member, 0.25) << key;
        EXPECT_THROW(EvalOptionTable::set(key, "fast", options), stplan::world::InputError) << key;
    }
    for (const auto &[key, member] :
         std::vector<std::pair<std::string, bool EvalOptions::*>>{{"oracle", &EvalOptions::oracle},
                                                                  {"realtime", &EvalOptions::realtime},
                                                                  {"planned_velocity", &EvalOptions::plannedVelocity},
                                                                  {"ceiling", &EvalOptions::ceiling}})
    {
        EvalOptions options;
        ASSERT_TRUE(EvalOptionTable::set(key, "yes", options)) << key;
        EXPECT_TRUE(options.*member) << key;
        ASSERT_TRUE(EvalOptionTable::set(key, "0", options)) << key;
        EXPECT_FALSE(options.*member) << key;
        EXPECT_THROW(EvalOptionTable::set(key, "maybe", options), stplan::world::InputError) << key;
    }
    EXPECT_EQ(numbers.size() + 5, EvalOptionTable::rows().size());

    EvalOptions options;
    EXPECT_TRUE(EvalOptionTable::set("planner.time_horizon", "3", options));
    EXPECT_EQ(options.plannerParameters.at("time_horizon"), "3");
    EXPECT_THROW(EvalOptionTable::set("planner.", "3", options), stplan::world::InputError);
    EXPECT_FALSE(EvalOptionTable::set("obstacles", "10", options));  // a scenario's key
}

TEST(EvalOptionTable, CheckRejectsEverySettingOutsideItsRange)
{
    EXPECT_NO_THROW(EvalOptionTable::check(EvalOptions()));
    for (const auto &row : EvalOptionTable::rows())
    {
        const auto *number = std::get_if<EvalOptionTable::NumberField>(&row.field);
        if (!number)
            continue;
        const std::string message = std::string("--set ") + row.key + ": must be a ";
        for (const double bad : {-1.0, std::numeric_limits<double>::infinity()})
        {
            EvalOptions options;
            options.*(number->member) = bad;
            try
            {
                EvalOptionTable::check(options);
                ADD_FAILURE() << row.key << " = " << bad << " passed the check";
            }
            catch (const stplan::world::InputError &e)
            {
                EXPECT_EQ(std::string(e.what()).rfind(message, 0), 0u) << e.what();
            }
        }
        EvalOptions zero;
        zero.*(number->member) = 0.0;
        if (number->range == EvalOptionTable::Range::POSITIVE)
            EXPECT_THROW(EvalOptionTable::check(zero), stplan::world::InputError) << row.key;
        else
            EXPECT_NO_THROW(EvalOptionTable::check(zero)) << row.key;
    }
}

TEST(EvalOptionTable, HelpListsEveryKey)
{
    const auto help = runTool({"--help"});
    ASSERT_EQ(help.code, 0);
    for (const auto &row : EvalOptionTable::rows())
        EXPECT_NE(help.out.find(row.key), std::string::npos) << row.key;
    EXPECT_NE(help.out.find("planner.PARAM"), std::string::npos);
}

TEST(EvalOptionTable, BenchRejectsExactlyTheClosedLoopOnlyKeys)
{
    std::set<std::string> closedLoopOnly;
    for (const auto &row : EvalOptionTable::rows())
    {
        if (row.closedLoopOnly)
            closedLoopOnly.insert(row.key);
        // An unknown scenario: a key bench accepts gets as far as loading it.
        const auto run = runTool({"bench", "--scenario", "nowhere", "--planner", "VO", "--set",
                                  std::string(row.key) + "=" + valueFor(row), "--out", scratch("x.log").string()});
        EXPECT_EQ(run.code, 2) << row.key;
        EXPECT_EQ(run.errors.find("a closed-loop setting, not used by stplan bench") != std::string::npos,
                  row.closedLoopOnly)
            << run.errors;
        EXPECT_EQ(run.errors.find("--scenario nowhere") != std::string::npos, !row.closedLoopOnly) << run.errors;
    }
    EXPECT_EQ(closedLoopOnly, (std::set<std::string>{"max_time", "realtime", "safety_margin", "planned_velocity",
                                                     "recorded_trials", "ceiling"}));

    // The others all reach the queries.
    const auto directory = scratch("bench");
    std::filesystem::create_directories(directory);
    std::vector<std::string> bench = {"bench",
                                      "--scenario",
                                      "sim",
                                      "--planner",
                                      "VO",
                                      "--runs",
                                      "1",
                                      "--seed",
                                      "2",
                                      "--out",
                                      (directory / "sim.log").string()};
    for (const auto &row : EvalOptionTable::rows())
        if (!row.closedLoopOnly)
            bench.insert(bench.end(), {"--set", std::string(row.key) + "=" + valueFor(row)});
    const auto run = runTool(bench);
    EXPECT_EQ(run.code, 0) << run.errors;
}

TEST(EvalOptionTable, BatchInfoRecordsEverySettingAndMergeKeepsIt)
{
    const auto single = scratch("single");
    const std::vector<std::string> eval = {"eval",
                                           "--scenario",
                                           "students003",
                                           "--planner",
                                           "VO",
                                           "--trials",
                                           "2",
                                           "--seed",
                                           "5",
                                           "--set",
                                           "max_time=12",
                                           "--set",
                                           "control_period=0.2",
                                           "--set",
                                           "oracle=true",
                                           "--set",
                                           "planner.time_horizon=3"};
    auto command = eval;
    command.insert(command.end(), {"--out", single.string()});
    ASSERT_EQ(runTool(command).code, 0);
    const std::string info = readFile(single / "batch.info");
    EXPECT_EQ(info,
              "parameter=\ncontrol_period=0.2\nmax_time=12\ngoal_tolerance=0.3\ntime_limit=0.1\nhorizon=5\n"
              "oracle=true\nrealtime=false\nsafety_margin=0\nplanned_velocity=false\nrecorded_trials=3\nceiling="
              "false\nplanner.time_"
              "horizon=3\n"
              // The batch's identity, which merge compares across shards.
              "batch.seed=5\nbatch.trials=2\nbatch.planners=VO\nbatch.setting.0.value=\n"
              "batch.setting.0.scenario=students003\nbatch.setting.0.description=students003, 0.4 s per annotation, "
              "boundary circle centre (7.73, 7.05) radius 7.1 m\n");

    const auto merged = scratch("merged");
    std::vector<std::string> merge = {"merge", "--out", merged.string()};
    for (int i = 0; i < 2; ++i)
    {
        command = eval;
        merge.push_back(scratch("shard" + std::to_string(i)).string());
        command.insert(command.end(), {"--out", merge.back(), "--shard", std::to_string(i) + "/2"});
        ASSERT_EQ(runTool(command).code, 0);
    }
    ASSERT_EQ(runTool(merge).code, 0);
    EXPECT_EQ(readFile(merged / "batch.info"), info);
}
