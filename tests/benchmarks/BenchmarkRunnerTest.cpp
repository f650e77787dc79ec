#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ToolRun.h"
#include "stplan/benchmarks/BenchmarkRunner.h"
#include "stplan/benchmarks/CommandLine.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/world/Exception.h"

using stplan::benchmarks::BenchmarkOptions;
using stplan::benchmarks::BenchmarkRunner;
using stplan::benchmarks::test::readFile;
using stplan::benchmarks::test::runTool;

namespace
{
const char *STATISTICS = "/usr/bin/ompl_benchmark_statistics";
// The version of the OMPL this build was configured against (CMake's ompl_VERSION), not the headers' macros.
const std::string OMPL_LINE = "OMPL version " STPLAN_CONFIGURED_OMPL_VERSION "\n";

std::filesystem::path scratch(const std::string &name)
{
    const auto path = std::filesystem::temp_directory_path() / ("stplan_bench_test_" + name);
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
    return path;
}

/** Runs a shell command and returns its standard output. */
std::string shell(const std::string &command)
{
    std::string output;
    if (FILE *pipe = popen(command.c_str(), "r"))
    {
        char buffer[4096];
        std::size_t n;
        while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0)
            output.append(buffer, n);
        pclose(pipe);
    }
    return output;
}

/** A one-line sqlite query through python3's sqlite3 module (or the sqlite3 tool): rows as "a|b|c" lines. */
std::string query(const std::filesystem::path &db, const std::string &sql)
{
    if (std::system("command -v sqlite3 > /dev/null 2>&1") == 0)
        return shell("sqlite3 '" + db.string() + "' \"" + sql + "\"");
    return shell(
        "/usr/bin/python3 -c \"import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); "
        "[print('|'.join(map(str, r))) for r in c.execute(sys.argv[2])]\" '" +
        db.string() + "' \"" + sql + "\"");
}

const stplan::scenarios::Scenario &sim()
{
    static const stplan::scenarios::Scenario scenario = stplan::scenarios::ScenarioCatalog(STPLAN_DATA_DIR).load("sim");
    return scenario;
}
}  // namespace

TEST(BenchmarkRunner, DrawsTheSnapshotsOfTheEvalTrials)
{
    const auto registry = stplan::planners::PlannerRegistry::withDefaults();
    BenchmarkOptions options;
    options.runs = 4;
    options.seed = 9;
    const BenchmarkRunner a(sim(), registry, options);
    const BenchmarkRunner b(sim(), registry, options);
    ASSERT_EQ(a.snapshotTimes().size(), 4u);
    EXPECT_EQ(a.snapshotTimes(), b.snapshotTimes());
    options.snapshotTimes = {12.5};
    EXPECT_EQ(BenchmarkRunner(sim(), registry, options).snapshotTimes(), std::vector<double>{12.5});
    options.runs = 0;
    EXPECT_THROW(BenchmarkRunner(sim(), registry, options), stplan::world::InputError);
}

// A snapshot time outside its range (1e300, a negative one, beyond MAX_SNAPSHOT_TIME) is an input error when the
// runner is made, not an internal error (exit 1) in the clearance check later.
TEST(BenchmarkRunner, RejectsSnapshotTimesOutsideTheirRange)
{
    const auto registry = stplan::planners::PlannerRegistry::withDefaults();
    BenchmarkOptions options;
    options.runs = 1;
    for (const double t : {1e300, -1.0, BenchmarkRunner::MAX_SNAPSHOT_TIME * 1.5})
    {
        options.snapshotTimes = {t};
        try
        {
            BenchmarkRunner(sim(), registry, options);
            ADD_FAILURE() << t << " was accepted";
        }
        catch (const stplan::world::InputError &e)
        {
            EXPECT_NE(std::string(e.what()).find("must be in [0, 1000000]"), std::string::npos) << e.what();
        }
    }
}

TEST(BenchmarkRunner, WritesALogThatOmplBenchmarkStatisticsTurnsIntoAPlannerArenaDatabase)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const auto registry = stplan::planners::PlannerRegistry::withDefaults();
    BenchmarkOptions options;
    options.runs = 3;
    options.timeLimit = 0.1;
    options.horizon = 8.0;
    options.plannerParameters["range"] = "2.0";  // RRTConnect's; WG has none, which is fine
    const BenchmarkRunner runner(sim(), registry, options);
    const auto dir = scratch("log");
    const auto log = dir / "sim.log";
    std::vector<stplan::benchmarks::BenchmarkSummaryRow> rows;
    {
        std::ofstream out(log);
        testing::internal::CaptureStderr();
        rows = runner.run({"WG", "RRTConnect"}, out);
        testing::internal::GetCapturedStderr();
    }
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].planner, "geometric_WG");
    EXPECT_EQ(rows[0].runs, 3);
    EXPECT_EQ(rows[1].planner, "geometric_RRTConnect");

    const std::string text = readFile(log);
    EXPECT_EQ(text.rfind(OMPL_LINE, 0), 0u) << text.substr(0, 40);
    for (const char *property :
         {"front_end_time_s REAL", "back_end_time_s REAL", "path_length_m REAL", "min_clearance_m REAL",
          "true_min_clearance_m REAL", "true_min_clearance_all_m REAL", "true_min_clearance_1s_m REAL",
          "arrival_time_s REAL", "snapshot INTEGER", "snapshot_time_s REAL"})
        EXPECT_NE(text.find(std::string("\n") + property + "\n"), std::string::npos) << property;
    // The state space has a name of its own, not OMPL's CompoundSpace<N>.
    EXPECT_NE(text.find("StateTimeSpace"), std::string::npos);
    EXPECT_EQ(text.find("CompoundSpace"), std::string::npos);
    EXPECT_NE(text.find("range = 2"), std::string::npos);  // the declared settings, as set

    if (!std::filesystem::exists(STATISTICS))
        GTEST_SKIP() << STATISTICS << " is not installed (Debian package ompl-demos): the log was not converted";
    const auto db = dir / "sim.db";
    const std::string output = shell(std::string(STATISTICS) + " '" + log.string() + "' -d '" + db.string() + "' 2>&1");
    ASSERT_TRUE(std::filesystem::exists(db)) << output;
    EXPECT_EQ(query(db, "SELECT version, runcount FROM experiments"), "OMPL " STPLAN_CONFIGURED_OMPL_VERSION "|3\n");
    EXPECT_EQ(query(db, "SELECT name FROM plannerConfigs ORDER BY id"), "geometric_WG\ngeometric_RRTConnect\n");
    EXPECT_NE(query(db, "SELECT settings FROM plannerConfigs WHERE name = 'geometric_RRTConnect'").find("range"),
              std::string::npos);
    EXPECT_EQ(query(db, "SELECT count(*) FROM runs"), "6\n");
    EXPECT_EQ(query(db, "SELECT count(*) FROM runs WHERE front_end_time_s IS NULL OR back_end_time_s IS NULL"), "0\n");
    EXPECT_EQ(query(db, "SELECT count(*) FROM runs WHERE correct_solution = 0"), "0\n");
    EXPECT_EQ(query(db, "SELECT count(*) FROM runs WHERE solved = 1 AND arrival_time_s IS NULL"), "0\n");
    // Metres, not the state space's weighted length: a solved run covers at least the start-goal distance (10 m in
    // the simulation, less the goal tolerance), and OMPL's length adds 1.5 x its duration on top.
    EXPECT_EQ(query(db, "SELECT count(*) FROM runs WHERE solved = 1 AND path_length_m < 9.5"), "0\n");
    EXPECT_EQ(query(db, "SELECT count(*) FROM runs WHERE solved = 1 AND path_length_m >= solution_length"), "0\n");
    // The obstacles the planner was given are a subset of all: their clearance cannot be the smaller one.
    EXPECT_EQ(query(db, "SELECT count(*) FROM runs WHERE true_min_clearance_m < true_min_clearance_all_m"), "0\n");
    // and the first second is part of the whole path.
    EXPECT_EQ(query(db, "SELECT count(*) FROM runs WHERE true_min_clearance_1s_m < true_min_clearance_all_m"), "0\n");
    // Planner Arena reads these tables; progress rows exist only for planners reporting progress properties.
    EXPECT_EQ(query(db,
                    "SELECT count(*) FROM sqlite_master WHERE name IN "
                    "('experiments', 'plannerConfigs', 'runs', 'progress', 'enums')"),
              "5\n");
}

// OMPL's Benchmark reads progress properties from a thread of its own; BIT*'s walk its graph while BIT* prunes it,
// which crashes a one-second run on sim (SIGSEGV), so they are hidden and five runs complete. A finished planner's
// runs are checkpointed before the next planner starts.
TEST(BenchmarkRunner, FiveOneSecondBITstarRunsCompleteAndFinishedPlannersAreCheckpointed)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const auto registry = stplan::planners::PlannerRegistry::withDefaults();
    BenchmarkOptions options;
    options.runs = 5;
    options.timeLimit = 1.0;
    const BenchmarkRunner runner(sim(), registry, options);
    std::vector<std::string> checkpoints;
    std::ostringstream log;
    testing::internal::CaptureStderr();
    const auto rows = runner.run({"WG", "BITstar"}, log, [&](const std::string &text) { checkpoints.push_back(text); });
    testing::internal::GetCapturedStderr();
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[1].planner, "geometric_BITstar");
    EXPECT_EQ(rows[1].runs, 5);
    ASSERT_EQ(checkpoints.size(), 1u);  // after WG, before BIT* started
    EXPECT_EQ(checkpoints[0].rfind(OMPL_LINE, 0), 0u);
    EXPECT_NE(checkpoints[0].find("geometric_WG"), std::string::npos);
    EXPECT_EQ(checkpoints[0].find("geometric_BITstar"), std::string::npos);
    EXPECT_NE(log.str().find("geometric_BITstar"), std::string::npos);
}

TEST(BenchmarkRunner, CommandLineRejectsAnUnknownPlannerWithExitCode2)
{
    const auto log = scratch("cli") / "x.log";
    const auto run = runTool({"bench", "--scenario", "sim", "--planner", "NoSuchPlanner", "--out", log.string()});
    EXPECT_EQ(run.code, 2);
    EXPECT_NE(run.errors.find("--planner NoSuchPlanner"), std::string::npos) << run.errors;
    EXPECT_FALSE(std::filesystem::exists(log));
}

TEST(BenchmarkRunner, CommandLineRejectsAParameterNoPlannerHasBeforeWritingAnything)
{
    const auto log = scratch("cli_param") / "x.log";
    const auto run = runTool(
        {"bench", "--scenario", "sim", "--planner", "VO,WG", "--set", "planner.range=1", "--out", log.string()});
    EXPECT_EQ(run.code, 2);
    EXPECT_NE(run.errors.find("planner.range=1: none of the planners"), std::string::npos) << run.errors;
    EXPECT_FALSE(std::filesystem::exists(log));
}

TEST(BenchmarkRunner, CommandLineWritesTheLog)
{
    const auto dir = scratch("cli_log");
    const auto log = dir / "stu3.log";
    const auto [code, table, errors] = runTool({"bench", "--scenario", "students003", "--planner", "VO,WG", "--runs",
                                                "2", "--time-limit", "0.1", "--seed", "4", "--out", log.string()});
    ASSERT_EQ(code, 0) << errors;
    EXPECT_NE(table.find("geometric_VO"), std::string::npos) << table;
    const std::string text = readFile(log);
    EXPECT_EQ(text.rfind(OMPL_LINE + "Experiment students003\n", 0), 0u) << text.substr(0, 60);
    EXPECT_NE(text.find("2 runs per planner"), std::string::npos);
}
