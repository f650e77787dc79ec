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
