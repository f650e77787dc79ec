#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "ToolRun.h"
#include "stplan/benchmarks/BatchFiles.h"
#include "stplan/benchmarks/CommandLine.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/world/Exception.h"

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
    // A budget ST-FE never uses up (0.1 s by default): the comparison must not depend on how fast the machine is
    // (the sanitizer build is ten times slower).
    const std::vector<std::string> sweep = {"sweep",     "--param",        "obstacles=10,30", "--scenario", "sim",
                                            "--planner", "ST-FE,Straight", "--trials",        "4",          "--seed",
                                            "3",         "--set",          "time_limit=5"};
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
    for (const char *file : {"trajectories.csv", "plans.csv", "scenes.csv"})
        EXPECT_EQ(readFile(singleDirectory / file), readFile(mergedDirectory / file)) << file;
    // Without the ceiling setting, no feasible column.
    EXPECT_EQ(readFile(singleDirectory / "runs.csv").find("feasible"), std::string::npos);
    // A shard holds only its slice: 2 settings x 2 planners x 4 trials = 16 jobs, 6 in shard 0 (jobs 0, 3, ...).
    const std::string shard0 = readFile(std::filesystem::path(shardDirectories[0]) / "runs.csv");
    EXPECT_EQ(std::count(shard0.begin(), shard0.end(), '\n'), 1 + 6);
}

TEST(BatchFiles, CeilingAddsFeasibleColumnsThatMergeBack)
{
    const auto singleDirectory = scratch("ceiling_single");
    const auto mergedDirectory = scratch("ceiling_merged");
    const std::vector<std::string> eval = {"eval", "--scenario", "sim", "--planner", "Straight,WG", "--trials",
                                           "3",    "--seed",     "2",   "--set",     "ceiling=true"};
    auto single = eval;
    single.insert(single.end(), {"--out", singleDirectory.string()});
    ASSERT_EQ(run(single), 0);
    std::vector<std::string> merge = {"merge", "--out", mergedDirectory.string()};
    for (int i = 0; i < 2; ++i)
    {
        auto shard = eval;
        const auto directory = scratch("ceiling_shard" + std::to_string(i)).string();
        shard.insert(shard.end(), {"--out", directory, "--shard", std::to_string(i) + "/2"});
        ASSERT_EQ(run(shard), 0);
        merge.push_back(directory);
    }
    ASSERT_EQ(run(merge), 0);
    const std::string runs = readFile(singleDirectory / "runs.csv");
    EXPECT_NE(runs.find(",mean_back_ms,feasible\n"), std::string::npos);
    // The simulation's default trials are open enough: every one is feasible, for both planners alike.
    EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 1 + 6);
    std::istringstream lines(runs);
    std::string line;
    std::getline(lines, line);
    while (std::getline(lines, line))
        EXPECT_EQ(line.substr(line.size() - 2), ",1") << line;
    EXPECT_NE(readFile(singleDirectory / "summary.csv").find(",feasible_rate\n"), std::string::npos);
    EXPECT_NE(readFile(singleDirectory / "summary_full.csv").find(",feasible_rate\n"), std::string::npos);
    for (const char *file : {"runs.csv", "summary.csv", "summary_full.csv", "runs_detail.csv"})
        EXPECT_EQ(withoutColumns(readFile(singleDirectory / file), TIMING),
                  withoutColumns(readFile(mergedDirectory / file), TIMING))
            << file;
}

namespace
{
/** The trial numbers (4th field of plans.csv, 3rd of scenes.csv) that a file's lines name. */
std::set<int> trialsIn(const std::string &text, std::size_t field)
{
    std::set<int> trials;
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);  // the header
    while (std::getline(lines, line))
    {
        std::istringstream fields(line);
        std::string value;
        for (std::size_t k = 0; k <= field; ++k)
            std::getline(fields, value, ',');
        trials.insert(std::stoi(value));
    }
    return trials;
}
}  // namespace

TEST(BatchFiles, RecordedTrialsSetsWhichTrialsWritePlansAndScenes)
{
    const auto byDefault = scratch("recorded_default");
    const auto five = scratch("recorded_five");
    const auto none = scratch("recorded_none");
    // ST-FE always has a plan (a partial one at worst), so every call writes lines.
    const std::vector<std::string> eval = {"eval",       "--scenario", "sim",         "--planner", "ST-FE",
                                           "--trials",   "6",          "--seed",      "4",         "--set",
                                           "max_time=3", "--set",      "obstacles=5", "--set",     "time_limit=5"};
    for (const auto &[directory, extra] : std::vector<std::pair<std::filesystem::path, std::vector<std::string>>>{
             {byDefault, {}}, {five, {"--set", "recorded_trials=5"}}, {none, {"--set", "recorded_trials=0"}}})
    {
        auto command = eval;
        command.insert(command.end(), {"--out", directory.string()});
        command.insert(command.end(), extra.begin(), extra.end());
        ASSERT_EQ(run(command), 0);
    }
    EXPECT_EQ(trialsIn(readFile(byDefault / "plans.csv"), 3), (std::set<int>{0, 1, 2}));
    EXPECT_EQ(trialsIn(readFile(byDefault / "scenes.csv"), 2), (std::set<int>{0, 1, 2}));
    EXPECT_EQ(trialsIn(readFile(five / "plans.csv"), 3), (std::set<int>{0, 1, 2, 3, 4}));
    EXPECT_EQ(trialsIn(readFile(five / "scenes.csv"), 2), (std::set<int>{0, 1, 2, 3, 4}));
    EXPECT_TRUE(trialsIn(readFile(none / "plans.csv"), 3).empty());
    EXPECT_TRUE(trialsIn(readFile(none / "scenes.csv"), 2).empty());
    // Recording changes nothing else.
    EXPECT_EQ(withoutColumns(readFile(byDefault / "runs.csv"), TIMING),
              withoutColumns(readFile(five / "runs.csv"), TIMING));
    const auto fractional =
        test::runTool({"eval", "--scenario", "sim", "--planner", "Straight", "--trials", "1", "--seed", "4", "--set",
                       "recorded_trials=2.5", "--out", scratch("recorded_bad").string()});
    EXPECT_EQ(fractional.code, 2);
    EXPECT_NE(
        fractional.errors.find("--set recorded_trials: must be a whole number in [0, 1000000000] trials, got 2.5"),
        std::string::npos)
        << fractional.errors;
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

namespace
{
/** A one-trial eval of Straight on sim into directory, with these extra options. */
test::ToolRun quickEval(const std::filesystem::path &directory, const std::vector<std::string> &extra = {})
{
    std::vector<std::string> arguments = {"eval",      "--scenario", "sim", "--planner", "Straight",         "--trials",
                                          "2",         "--seed",     "4",   "--out",     directory.string(), "--set",
                                          "max_time=5"};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return test::runTool(arguments);
}

/** The entries beside path whose names start with its name and ".partial" (a staging folder left behind). */
std::size_t stagingFoldersBeside(const std::filesystem::path &path)
{
    std::size_t count = 0;
    for (const auto &entry : std::filesystem::directory_iterator(path.parent_path()))
        if (entry.path().filename().string().rfind(path.filename().string() + ".partial", 0) == 0)
            ++count;
    return count;
}
}  // namespace

// The files are written beside the folder and moved in, so an output that is a link (here runs.csv to /dev/full) is
// replaced by the whole file, never left empty behind a "wrote" and exit 0.
TEST(BatchFiles, OutputReplacesWhatIsThereWithWholeFiles)
{
    const auto directory = scratch("devfull");
    std::filesystem::create_directories(directory);
    std::filesystem::create_symlink("/dev/full", directory / "runs.csv");
    // With a slash after the name, the staging folder is still beside the folder, not in it.
    const auto run = quickEval(directory.string() + "/");
    ASSERT_EQ(run.code, 0) << run.errors;
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(directory), std::filesystem::directory_iterator()), 8);
    ASSERT_FALSE(std::filesystem::is_symlink(directory / "runs.csv"));
    const std::string runs = readFile(directory / "runs.csv");
    EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 3) << runs;
    EXPECT_EQ(stagingFoldersBeside(directory), 0u);
}

// A blocked summary.csv (a folder of that name) is exit 2 and leaves no runs.csv behind either.
TEST(BatchFiles, BlockedOutputLeavesNothingHalf)
{
    const auto directory = scratch("blocked");
    std::filesystem::create_directories(directory / "summary.csv");
    const auto run = quickEval(directory);
    EXPECT_EQ(run.code, 2);
    EXPECT_NE(run.errors.find("cannot replace summary.csv, a folder"), std::string::npos) << run.errors;
    EXPECT_EQ(run.errors.find("wrote"), std::string::npos) << run.errors;
    EXPECT_FALSE(std::filesystem::exists(directory / "runs.csv"));
    EXPECT_EQ(stagingFoldersBeside(directory), 0u);
}

// An --out that cannot be written is found before the first trial runs, not after the whole batch.
TEST(BatchFiles, UnwritableOutIsFoundBeforeTheFirstTrial)
{
    const auto file = scratch("plain_file");
    std::ofstream(file) << "not a folder\n";
    for (const auto &out : {file, file / "sub"})
    {
        const auto run = quickEval(out);
        EXPECT_EQ(run.code, 2) << out;
        EXPECT_NE(run.errors.find("--out " + out.string()), std::string::npos) << run.errors;
        EXPECT_EQ(run.errors.find("trials done"), std::string::npos) << run.errors;
    }
}

// merge names the file and line of a malformed shard and leaves no partial output; it refuses shards of different
// batches (another seed, another scenario) instead of merging them with exit 0.
TEST(BatchFiles, MergeNamesTheLineAndRejectsShardsOfAnotherBatch)
{
    const auto shard0 = scratch("m_shard0");
    const auto shard1 = scratch("m_shard1");
    ASSERT_EQ(quickEval(shard0, {"--shard", "0/2"}).code, 0);
    ASSERT_EQ(quickEval(shard1, {"--shard", "1/2"}).code, 0);
    const auto merged = scratch("m_merged");
    ASSERT_EQ(run({"merge", "--out", merged.string(), shard0.string(), shard1.string()}), 0);
    EXPECT_EQ(readFile(merged / "batch.info"), readFile(shard0 / "batch.info"));
    std::filesystem::remove_all(merged);

    const auto expectRejected = [&](const std::vector<std::string> &shards, const std::string &mention)
    {
        std::vector<std::string> merge = {"merge", "--out", merged.string()};
        merge.insert(merge.end(), shards.begin(), shards.end());
        const auto result = test::runTool(merge);
        EXPECT_EQ(result.code, 2) << mention;
        EXPECT_NE(result.errors.find(mention), std::string::npos) << result.errors;
        EXPECT_EQ(std::count(result.errors.begin(), result.errors.end(), '\n'), 1) << result.errors;
        EXPECT_FALSE(std::filesystem::exists(merged)) << mention;
        EXPECT_EQ(stagingFoldersBeside(merged), 0u) << mention;
    };
    const auto otherSeed = scratch("m_seed");
    ASSERT_EQ(test::runTool({"eval", "--scenario", "sim", "--planner", "Straight", "--trials", "2", "--seed", "5",
                             "--out", otherSeed.string(), "--set", "max_time=5", "--shard", "1/2"})
                  .code,
              0);
    expectRejected({shard0.string(), otherSeed.string()}, otherSeed.string() + "/batch.info:13: batch.seed=5 where " +
                                                              shard0.string() +
                                                              "/batch.info has batch.seed=4 (not shards of one batch)");
    const auto otherScenario = scratch("m_scenario");
    ASSERT_EQ(
        test::runTool({"eval", "--scenario", "sim", "--planner", "Straight", "--trials", "2", "--seed", "4", "--out",
                       otherScenario.string(), "--set", "max_time=5", "--set", "obstacles=3", "--shard", "1/2"})
            .code,
        0);
    expectRejected(
        {shard0.string(), otherScenario.string()},
        otherScenario.string() + "/batch.info:18: batch.setting.0.description=simulation 10x10 m, 3 obstacles");

    std::string trajectories = readFile(shard1 / "trajectories.csv");
    std::ofstream(shard1 / "trajectories.csv") << trajectories << "1,2,3\n";
    const std::size_t badLine =
        static_cast<std::size_t>(std::count(trajectories.begin(), trajectories.end(), '\n')) + 1;
    expectRejected({shard0.string(), shard1.string()},
                   shard1.string() + "/trajectories.csv:" + std::to_string(badLine) + ": expected 7 fields, found 3");

    std::string detail = readFile(shard1 / "runs_detail.csv");
    std::ofstream(shard1 / "runs_detail.csv")
        << detail.substr(0, detail.find('\n') + 1) << "0,7" << detail.substr(detail.find('\n') + 4);
    expectRejected({shard0.string(), shard1.string()},
                   shard1.string() + "/runs_detail.csv:2: setting or planner index outside the batch");
}
