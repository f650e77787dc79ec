#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "ToolRun.h"
#include "stplan/benchmarks/CommandLine.h"

using stplan::benchmarks::runCommandLine;
using stplan::benchmarks::test::readFile;
using stplan::benchmarks::test::runTool;

namespace
{
/** The CSV without the wall-clock timing columns (the last n of each row). */
std::string withoutLastColumns(const std::string &csv, int n)
{
    std::stringstream in(csv);
    std::string line;
    std::string out;
    while (std::getline(in, line))
    {
        for (int i = 0; i < n; ++i)
            line = line.substr(0, line.rfind(','));
        out += line + '\n';
    }
    return out;
}

const std::string RESOURCES = STPLAN_TEST_RESOURCES_DIR;

std::filesystem::path scratch(const std::string &name)
{
    const auto path = std::filesystem::temp_directory_path() / ("stplan_cli_test_" + name);
    std::filesystem::remove_all(path);
    return path;
}
}  // namespace

TEST(CommandLine, PlannersListsOneNamePerLine)
{
    testing::internal::CaptureStdout();
    EXPECT_EQ(runCommandLine({"planners"}), 0);
    const std::string out = testing::internal::GetCapturedStdout();
    EXPECT_NE(out.find("Straight\n"), std::string::npos);
}

TEST(CommandLine, EvalWritesTheContractsColumnsReproducibly)
{
    const auto dirA = scratch("a");
    const auto dirB = scratch("b");
    const std::vector<std::string> common = {"eval",     "--scenario", "students003", "--planner", "Straight",
                                             "--trials", "5",          "--seed",      "1",         "--out"};
    auto a = common;
    a.push_back(dirA.string());
    auto b = common;
    b.push_back(dirB.string());
    ASSERT_EQ(runTool(a).code, 0);
    ASSERT_EQ(runTool(b).code, 0);
    const std::string runsA = readFile(dirA / "runs.csv");
    const std::string summaryA = readFile(dirA / "summary.csv");
    EXPECT_EQ(runsA.substr(0, runsA.find('\n')),
              "planner,scenario,trial,seed,start_time,success,outcome,time_cost,path_length,min_clearance,"
              "mean_sq_accel,mean_plan_ms,p95_plan_ms,mean_front_ms,mean_back_ms");
    EXPECT_EQ(summaryA.substr(0, summaryA.find('\n')),
              "planner,scenario,trials,success_rate,mean_time_cost,mean_plan_ms,p95_plan_ms");
    EXPECT_EQ(std::count(runsA.begin(), runsA.end(), '\n'), 6);
    EXPECT_EQ(std::count(summaryA.begin(), summaryA.end(), '\n'), 2);
    // Everything but the wall-clock columns is identical run to run.
    EXPECT_EQ(withoutLastColumns(runsA, 4), withoutLastColumns(readFile(dirB / "runs.csv"), 4));
    EXPECT_EQ(withoutLastColumns(summaryA, 2), withoutLastColumns(readFile(dirB / "summary.csv"), 2));
}

TEST(CommandLine, BadInputExitsWithCodeTwoAndOneLine)
{
    const std::string out = scratch("bad").string();
    struct Case
    {
        std::vector<std::string> arguments;
        std::string mention;
    };
    const auto evalWithSet = [&out](const std::string &set) -> std::vector<std::string>
    {
        return {"eval",   "--scenario", "sim",   "--planner", "Straight", "--trials", "1",
                "--seed", "1",          "--out", out,         "--set",    set};
    };
    const std::vector<Case> cases = {
        {{"eval", "--scenario", "nowhere", "--planner", "Straight", "--trials", "1", "--seed", "1", "--out", out},
         "--scenario nowhere"},
        {{"eval", "--scenario", "sim", "--planner", "Teleport", "--trials", "1", "--seed", "1", "--out", out},
         "--planner Teleport"},
        {{"eval", "--scenario", "sim", "--planner", "Straight", "--trials", "x", "--seed", "1", "--out", out},
         "--trials"},
        {{"eval", "--scenario", "sim", "--planner", "Straight", "--trials", "0", "--seed", "1", "--out", out},
         "--trials"},
        // A planner or a swept value named twice would run twice over the same trials.
        {{"eval", "--scenario", "sim", "--planner", "ST,VO,ST", "--trials", "1", "--seed", "1", "--out", out},
         "--planner ST,VO,ST: 'ST' is named twice"},
        {{"sweep", "--param", "obstacles=10,20,10", "--scenario", "sim", "--planner", "VO", "--trials", "1", "--seed",
          "1", "--out", out},
         "--param 10,20,10: '10' is named twice"},
        {{"bench", "--scenario", "sim", "--planner", "VO,VO", "--runs", "1", "--out", out + ".log"},
         "--planner VO,VO: 'VO' is named twice"},
        {evalWithSet("time_limit=nan"), "--set time_limit"},
        {evalWithSet("obstacles=inf"), "--set obstacles"},
        {evalWithSet("colour=blue"), "--set colour"},
        {evalWithSet("planner.no_such=1"), "--set planner.no_such"},
        {{"eval", "--scenario", "sim", "--planner", "Straight", "--trials", "1", "--out", out}, "--seed"},
        {{"eval", "--scenario", "sim", "--bogus", "1"}, "--bogus"},
        {{"frobnicate"}, "frobnicate"},
    };
    for (const auto &c : cases)
    {
        const auto run = runTool(c.arguments);
        const std::string &errors = run.errors;
        EXPECT_EQ(run.code, 2) << c.mention;
        EXPECT_NE(errors.find(c.mention), std::string::npos) << errors;
        EXPECT_EQ(std::count(errors.begin(), errors.end(), '\n'), 1) << errors;
    }
}

// A number out of its documented range is exit 2 and one line naming the option, found before any trial runs.
// Nothing is cut to fit (4294967297 trials would wrap to 1 trial, and 2147483648 to an internal error), and nothing that
// is accepted overflows later (max_time 5e8 would hang in scenes.csv, time_limit 9e9 would stop every planning call
// at once, control_period 1e-300 and bench --at 1e300 would be internal errors).
TEST(CommandLine, NumbersOutsideTheirRangeExitTwoNamingTheOption)
{
    const std::string out = scratch("range").string();
    const std::vector<std::string> eval = {"eval",     "--scenario", "sim",    "--planner", "Straight",
                                           "--trials", "1",          "--seed", "1"};
    const auto with = [&](const std::vector<std::string> &extra, const std::string &trials = "1")
    {
        auto arguments = eval;
        arguments[6] = trials;
        arguments.insert(arguments.end(), {"--out", out});
        arguments.insert(arguments.end(), extra.begin(), extra.end());
        return arguments;
    };
    struct Case
    {
        std::vector<std::string> arguments;
        std::string mention;
    };
    const std::string log = scratch("range.log").string();
    const std::vector<Case> cases = {
        {with({}, "2147483648"), "--trials 2147483648: must be at most 1000000"},
        {with({}, "4294967297"), "--trials 4294967297: must be at most 1000000"},
        {with({}, "1000001"), "--trials 1000001: must be at most 1000000"},
        {with({"--jobs", "2147483648"}), "--jobs 2147483648: must be at most 256"},
        {with({"--shard", "0/4294967297"}), "--shard 4294967297: must be at most 1000000"},
        {with({"--set", "control_period=1e-300"}), "--set control_period: must be a number in [0.001, 3600] s"},
        {with({"--set", "time_limit=9e9"}), "--set time_limit: must be a number in [0.001, 3600] s"},
        {with({"--set", "max_time=5e8"}), "--set max_time: must be a number in [0.001, 86400] s"},
        {with({"--set", "horizon=1e300"}), "--set horizon: must be a number in [0.001, 86400] s"},
        {with({"--set", "goal_tolerance=1e9"}), "--set goal_tolerance: must be a number in [0, 1000] m"},
        {with({"--set", "safety_margin=101"}), "--set safety_margin: must be a number in [0, 100] m"},
        // What one input may expand to: control periods per trial, trials per batch.
        {with({"--set", "max_time=86400", "--set", "control_period=0.01"}), "more than 1000000"},
        {{"eval", "--scenario", "sim", "--planner", "Straight,VO", "--trials", "600000", "--seed", "1", "--out", out},
         "more than 1000000 trials in one batch"},
        {{"bench", "--scenario", "sim", "--planner", "VO", "--runs", "1", "--at", "1e300", "--out", log},
         "--at 1e300: must be in [0, 1000000]"},
        {{"bench", "--scenario", "sim", "--planner", "VO", "--runs", "100001", "--out", log},
         "--runs 100001: must be at most 100000"},
        {{"bench", "--scenario", "sim", "--planner", "VO", "--time-limit", "9e9", "--out", log},
         "--time-limit 9e9: must be in [0.001, 3600]"},
        {{"bench", "--scenario", "sim", "--planner", "VO", "--seed", "9223372036854775808", "--out", log}, "--seed"},
        // What a batch may expand to: control periods in all, recorded planning calls and scenes.csv rows, worlds in
        // memory at once (the sim's 40 obstacles over 86400 s are about 1e6 samples), the ceiling's window, and
        // bench's runs x time limit. (After the other bench cases: drawing a simulated world starts OMPL's RNG,
        // which bench's --seed then may not reseed.)
        {with({"--set", "max_time=86400"}, "1000"), "--trials 1000: the batch's trials may run 864000000 control "
                                                    "periods (trials x max_time / control_period), more than 50000000"},
        {with({"--set", "max_time=86400", "--set", "recorded_trials=1000"}, "50"),
         "--set recorded_trials: the recorded trials may make 43200000 planning calls for plans.csv, more than 5000000"},
        {with({"--set", "max_time=86400"}, "3"), "--set recorded_trials: the recorded trials' obstacles would be "},
        {with({"--set", "duration=86400", "--jobs", "256"}, "256"), "--jobs 256: the settings' worlds and one per thread"},
        {with({"--set", "ceiling=true", "--set", "max_time=3601"}),
         "--set ceiling: needs max_time <= 3600 s (the longest window of the ceiling's lattice search), got 3601"},
        {{"bench", "--scenario", "sim", "--planner", "VO", "--runs", "100000", "--time-limit", "1", "--out", log},
         "--runs 100000: 100000 runs x --time-limit 1 s is more than 86400 s per planner"},
    };
    for (const auto &c : cases)
    {
        const auto run = runTool(c.arguments);
        EXPECT_EQ(run.code, 2) << c.mention << ": " << run.errors;
        EXPECT_NE(run.errors.find(c.mention), std::string::npos) << run.errors;
        EXPECT_EQ(std::count(run.errors.begin(), run.errors.end(), '\n'), 1) << run.errors;
        EXPECT_FALSE(std::filesystem::exists(out)) << c.mention;
        EXPECT_FALSE(std::filesystem::exists(log)) << c.mention;
    }
    // The ends of the ranges are accepted.
    const auto edge = runTool(with({"--set", "max_time=2", "--set", "control_period=3600", "--set", "time_limit=0.001",
                                    "--set", "safety_margin=100", "--set", "goal_tolerance=1000"}));
    EXPECT_EQ(edge.code, 0) << edge.errors;
}

// A failed bench leaves no log (not even a 0-byte one), and a log that cannot be written (here FILE.log.tmp is
// /dev/full) is exit 2, not "wrote".
TEST(CommandLine, BenchLogIsWrittenWholeOrNotAtAll)
{
    const auto log = scratch("full.log");
    const std::filesystem::path partial = log.string() + ".tmp";
    std::filesystem::remove(partial);
    std::filesystem::create_symlink("/dev/full", partial);
    const auto run = runTool({"bench", "--scenario", "sim", "--planner", "VO", "--runs", "1", "--time-limit", "0.05",
                              "--seed", "1", "--out", log.string()});
    EXPECT_EQ(run.code, 2) << run.errors;
    EXPECT_NE(run.errors.find("--out " + log.string() + ": cannot write " + partial.string()), std::string::npos)
        << run.errors;
    EXPECT_EQ(run.errors.find("wrote"), std::string::npos) << run.errors;
    EXPECT_FALSE(std::filesystem::exists(log));
    EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(partial)));

    const auto good = runTool({"bench", "--scenario", "sim", "--planner", "VO", "--runs", "1", "--time-limit", "0.05",
                               "--seed", "1", "--out", log.string()});
    EXPECT_EQ(good.code, 0) << good.errors;
    EXPECT_NE(readFile(log).find("OMPL version"), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(partial));
}

// The last two tests run after the file's others: their runs start OMPL's RNG, which OMPL then refuses to reseed in
// the same process (the bench runs above print an error when it has started).
TEST(CommandLine, ProgressOffATerminalIsPlainLines)
{
    // The tests capture standard error into a file, as a log would: no carriage returns, every update its own line
    // (the first and the last at least).
    const auto run = runTool({"eval", "--scenario", "sim", "--planner", "VO,DC", "--trials", "3", "--seed", "1",
                              "--out", scratch("progress").string()});
    ASSERT_EQ(run.code, 0) << run.errors;
    EXPECT_EQ(run.errors.find('\r'), std::string::npos) << run.errors;
    EXPECT_NE(run.errors.find("on sim: 1/6 trials done"), std::string::npos) << run.errors;
    EXPECT_NE(run.errors.find("on sim: 6/6 trials done"), std::string::npos) << run.errors;
}

TEST(CommandLine, BenchProgressOffATerminalIsPlainLines)
{
    const auto bench = runTool({"bench", "--scenario", "sim", "--planner", "VO", "--runs", "2", "--time-limit", "0.05",
                                "--seed", "1", "--out", scratch("progress.log").string()});
    ASSERT_EQ(bench.code, 0) << bench.errors;
    EXPECT_EQ(bench.errors.find('\r'), std::string::npos) << bench.errors;
    EXPECT_NE(bench.errors.find("bench: VO run 1/2\n"), std::string::npos) << bench.errors;
}

TEST(CommandLine, PlannerParametersOutsideTheirDeclaredRangeExitTwo)
{
    // OMPL's setters do not check the ranges their planners declare (RRT*'s range ran with -1); stplan does.
    const auto run = runTool({"eval", "--scenario", "sim", "--planner", "RRTstar", "--trials", "1", "--seed", "1",
                              "--out", scratch("declared").string(), "--set", "planner.range=-1"});
    EXPECT_EQ(run.code, 2) << run.errors;
    EXPECT_NE(run.errors.find("stplan: --set planner.range=-1: must be in [0, 10000], the range the planner declares"),
              std::string::npos)
        << run.errors;
}
