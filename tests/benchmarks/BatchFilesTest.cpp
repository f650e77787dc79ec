#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "ToolRun.h"
#include "stplan/benchmarks/BatchFiles.h"
#include "stplan/benchmarks/CommandLine.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/spaces/Exception.h"

using namespace stplan;
using namespace stplan::benchmarks;
using stplan::benchmarks::test::readFile;

namespace
{
/** The CSV with the named columns blanked (the wall-clock timing columns). */
std::string withoutColumns(const std::string &csv, const std::vector<std::string> &names)
{
    std::stringstream in(csv);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    {
        std::stringstream h(line);
        std::string field;
        while (std::getline(h, field, ','))
            header.push_back(field);
    }
    std::string out = line + '\n';
    while (std::getline(in, line))
    {
        std::stringstream l(line);
        std::string field;
        for (std::size_t i = 0; std::getline(l, field, ','); ++i)
        {
            const bool blank = i < header.size() && std::find(names.begin(), names.end(), header[i]) != names.end();
            out += (blank ? std::string("-") : field) + ',';
        }
        out += '\n';
    }
    return out;
}

const std::vector<std::string> TIMING = {"mean_plan_ms", "p95_plan_ms", "mean_front_ms", "mean_back_ms",
                                         "plan_ms",      "front_ms",    "back_ms",       "mean_sq_accel_success"};

std::filesystem::path scratch(const std::string &name)
{
    const auto path = std::filesystem::temp_directory_path() / ("stplan_batch_test_" + name);
    std::filesystem::remove_all(path);
    return path;
}

int run(const std::vector<std::string> &arguments)
{
    return test::runTool(arguments).code;
}
}  // namespace

TEST(BatchFiles, MergedShardsEqualTheSingleRun)
{
    const auto singleDirectory = scratch("single");
    const auto mergedDirectory = scratch("merged");
    const std::vector<std::string> sweep = {"sweep",     "--param",        "obstacles=10,30", "--scenario", "sim",
                                            "--planner", "ST-FE,Straight", "--trials",        "4",          "--seed",
                                            "3"};
    auto single = sweep;
    single.insert(single.end(), {"--out", singleDirectory.string(), "--jobs", "2"});
    ASSERT_EQ(run(single), 0);
    std::vector<std::string> shardDirectories;
    for (int i = 0; i < 3; ++i)
    {
        auto shard = sweep;
        shardDirectories.push_back(scratch("shard" + std::to_string(i)).string());
        shard.insert(shard.end(), {"--out", shardDirectories.back(), "--shard", std::to_string(i) + "/3"});
        ASSERT_EQ(run(shard), 0);
    }
    std::vector<std::string> merge = {"merge", "--out", mergedDirectory.string()};
    merge.insert(merge.end(), shardDirectories.begin(), shardDirectories.end());
    ASSERT_EQ(run(merge), 0);
    for (const char *file : {"runs.csv", "summary.csv", "summary_full.csv", "runs_detail.csv"})
        EXPECT_EQ(withoutColumns(readFile(singleDirectory / file), TIMING),
                  withoutColumns(readFile(mergedDirectory / file), TIMING))
            << file;
    for (const char *file : {"trajectories.csv", "scenes.csv"})
        EXPECT_EQ(readFile(singleDirectory / file), readFile(mergedDirectory / file)) << file;
    // A shard holds only its slice: 2 settings x 2 planners x 4 trials = 16 jobs, 6 in shard 0 (jobs 0, 3, ...).
    const std::string shard0 = readFile(std::filesystem::path(shardDirectories[0]) / "runs.csv");
    EXPECT_EQ(std::count(shard0.begin(), shard0.end(), '\n'), 1 + 6);
}

TEST(BatchFiles, SweepSummaryLeadsWithTheParameter)
{
    const auto directory = scratch("sweep");
    ASSERT_EQ(run({"sweep", "--param", "safe_distance=0.2,0.4", "--scenario", "sim", "--planner", "ST-FE", "--trials",
                   "2", "--seed", "1", "--out", directory.string()}),
              0);
    const std::string summary = readFile(directory / "summary.csv");
    EXPECT_EQ(summary.substr(0, summary.find('\n')),
              "safe_distance,planner,scenario,trials,success_rate,mean_time_cost,mean_plan_ms,p95_plan_ms");
    EXPECT_NE(summary.find("\n0.2,ST-FE,sim,2,"), std::string::npos);
    EXPECT_NE(summary.find("\n0.4,ST-FE,sim,2,"), std::string::npos);
}

TEST(BatchFiles, ShardAndMergeRejectBadInput)
{
    EXPECT_EQ(run({"eval", "--scenario", "sim", "--planner", "ST-FE", "--trials", "1", "--seed", "1", "--out",
                   scratch("bad").string(), "--shard", "3/3"}),
              2);
    EXPECT_EQ(run({"merge", "--out", scratch("bad2").string(), scratch("nothing").string()}), 2);
}

TEST(EvalReport, WilsonIntervalMatchesTheFormula)
{
    // 8 of 10: the Wilson 95 % interval is [0.4902, 0.9433].
    const auto [low, high] = EvalReport::wilsonInterval(8, 10);
    EXPECT_NEAR(low, 0.4902, 1e-4);
    EXPECT_NEAR(high, 0.9433, 1e-4);
    const auto [zeroLow, zeroHigh] = EvalReport::wilsonInterval(0, 30);
    EXPECT_DOUBLE_EQ(zeroLow, 0.0);
    EXPECT_NEAR(zeroHigh, 0.1135, 1e-4);
}
