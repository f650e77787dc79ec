#include "stplan/benchmarks/CommandLine.h"

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "TextValues.h"
#include "stplan/benchmarks/BatchFiles.h"
#include "stplan/benchmarks/BenchmarkRunner.h"
#include "stplan/benchmarks/ClosedLoopRunner.h"
#include "stplan/benchmarks/EvalOptionTable.h"
#include "stplan/benchmarks/EvalReport.h"
#include "stplan/benchmarks/TrialBatch.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/world/Exception.h"

#ifndef STPLAN_DATA_DIR
#define STPLAN_DATA_DIR "data"
#endif

namespace stplan::benchmarks
{
namespace
{
using detail::parseInteger;
using detail::parseNumberIn;

/** The ranges of the integer options (DESIGN.md Section 8.1). */
constexpr long long MAX_TRIALS = 1000000;
constexpr long long MAX_SEED = std::numeric_limits<long long>::max();
constexpr long long MAX_JOBS = 256;
constexpr long long MAX_SHARDS = 1000000;
constexpr long long MAX_RUNS = 100000;
/** bench --time-limit: the range of --set time_limit. */
constexpr double MIN_TIME_LIMIT = 1e-3;
constexpr double MAX_TIME_LIMIT = 3600.0;

const char *COMMANDS =
    "usage: stplan planners [--describe]\n"
    "       stplan eval --scenario NAME --planner P1[,P2...] --trials N --seed S [--set key=value]... --out DIR\n"
    "                   [--jobs N] [--shard i/n]\n"
    "       stplan sweep --param NAME=V1,V2,... (then the eval options; NAME is a --set key or scenario)\n"
    "       stplan merge --out DIR SHARD_DIR...\n"
    "       stplan bench --scenario NAME --planner P1[,P2...] [--runs N] [--time-limit SECONDS] [--seed S]\n"
    "                    [--at T1[,T2...]] [--set key=value]... --out FILE.log\n";

/** The width of the widest line of COMMANDS, which the paragraph after them keeps to. */
constexpr std::size_t USAGE_WIDTH = 106;

/** The words of text on lines of at most width characters (a longer word has a line of its own). */
std::string wrapWords(const std::string &text, std::size_t width)
{
    std::stringstream words(text);
    std::string word;
    std::string wrapped;
    std::size_t lineLength = 0;
    while (words >> word)
    {
        if (lineLength > 0)
        {
            const bool fits = lineLength + 1 + word.size() <= width;
            wrapped += fits ? ' ' : '\n';
            lineLength = fits ? lineLength + 1 : 0;
        }
        wrapped += word;
        lineLength += word.size();
    }
    return wrapped + '\n';
}

/** stplan --help: the commands, then the scenario names and the --set keys, those of EvalOptionTable first. */
std::string usage()
{
    std::string keys;
    for (const auto &row : EvalOptionTable::rows())
        keys += (keys.empty() ? "" : ", ") + std::string(row.key);
    const std::string names =
        "NAME is sim, a sequence (students001, students003, crowds_zara01, crowds_zara02, crowds_zara03, biwi_eth, "
        "biwi_hotel), or a path to an ETH/UCY-layout dataset or a .yaml scenario. --set keys: " +
        keys +
        "; planner.PARAM for a planner parameter; scenario keys (sim: obstacles, speed_min, speed_max, safe_distance, "
        "v_max, size, duration; sequences: period, safe_distance, v_max).";
    return std::string(COMMANDS) + "\n" + wrapWords(names, USAGE_WIDTH);
}

std::string dataDirectory()
{
    if (const char *env = std::getenv("STPLAN_DATA_DIR"))
        return env;
    return STPLAN_DATA_DIR;
}

/** The comma-separated items of an option's value; with distinct, an item named twice is an error (a planner or a
    swept value would run twice over the same trials). */
std::vector<std::string> splitList(const std::string &text, const std::string &option, bool distinct = false)
{
    const std::vector<std::string> items = detail::splitFields(text, ',');
    for (const auto &item : items)
        if (item.empty())
            throw world::InputError(option + " " + text + ": empty name in the list");
    if (items.empty())
        throw world::InputError(option + ": needs at least one name");
    for (std::size_t i = 0; distinct && i < items.size(); ++i)
        if (std::find(items.begin(), items.begin() + static_cast<std::ptrdiff_t>(i), items[i]) !=
            items.begin() + static_cast<std::ptrdiff_t>(i))
            throw world::InputError(option + " " + text + ": '" + items[i] + "' is named twice");
    return items;
}

/** Options after the subcommand: --name value pairs, --set may repeat. */
struct ParsedOptions
{
    std::map<std::string, std::string> single;
    std::vector<std::string> sets;
};

ParsedOptions parseOptions(const std::vector<std::string> &args, std::size_t first,
                           const std::set<std::string> &allowed)
{
    ParsedOptions parsed;
    for (std::size_t i = first; i < args.size(); ++i)
    {
        const std::string &name = args[i];
        if (allowed.count(name) == 0)
            throw world::InputError(name + ": unknown option (see stplan --help)");
        if (i + 1 >= args.size())
            throw world::InputError(name + ": needs a value");
        const std::string &value = args[++i];
        if (name == "--set")
            parsed.sets.push_back(value);
        else if (!parsed.single.emplace(name, value).second)
            throw world::InputError(name + ": given twice");
    }
    return parsed;
}

std::string require(const ParsedOptions &parsed, const std::string &name)
{
    const auto it = parsed.single.find(name);
    if (it == parsed.single.end())
        throw world::InputError(name + ": missing (see stplan --help)");
    return it->second;
}

/** The value of an optional option, or null. */
const std::string *findOption(const ParsedOptions &parsed, const std::string &name)
{
    const auto it = parsed.single.find(name);
    return it == parsed.single.end() ? nullptr : &it->second;
}

/** Throws the one-line "unknown planner" error for the first name the registry does not know, before any work. */
void requireKnownPlanners(const planners::PlannerRegistry &registry, const std::vector<std::string> &names)
{
    for (const auto &name : names)
        if (!registry.contains(name))
            registry.create(name, nullptr);
}

/** Sorts the --set key=value pairs into closed-loop (with planner) and scenario settings. */
void applySets(const std::vector<std::string> &sets, EvalOptions &eval, scenarios::ScenarioOptions &scenario)
{
    for (const auto &set : sets)
    {
        const auto equals = set.find('=');
        if (equals == std::string::npos || equals == 0)
            throw world::InputError("--set " + set + ": expected key=value");
        const std::string key = set.substr(0, equals);
        const std::string value = set.substr(equals + 1);
        if (!EvalOptionTable::set(key, value, eval))
            scenario.overrides[key] = value;  // checked by the scenario that reads it
    }
}

int commandPlanners(const std::vector<std::string> &args)
{
    const bool describe = args.size() == 2 && args[1] == "--describe";
    if (args.size() > 1 && !describe)
        throw world::InputError(args[1] + ": unknown option (stplan planners [--describe])");
    const auto registry = planners::PlannerRegistry::withDefaults();
    for (const auto &name : registry.names())
        if (describe)
            std::cout << name << '\t' << registry.description(name) << '\n';
        else
            std::cout << name << '\n';
    return 0;
}

/** The options eval and sweep share. */
struct BatchArguments
{
    std::string scenario;
    std::vector<std::string> planners;
    int trials{0};
    std::uint64_t seed{0};
    std::string out;
    std::vector<std::string> sets;
    int jobs{1};
    Shard shard;
};

BatchArguments parseBatchArguments(const ParsedOptions &parsed)
{
    BatchArguments arguments;
    arguments.scenario = require(parsed, "--scenario");
    arguments.planners = splitList(require(parsed, "--planner"), "--planner", true);
    arguments.trials = static_cast<int>(parseInteger(require(parsed, "--trials"), "--trials", 1, MAX_TRIALS));
    arguments.seed = static_cast<std::uint64_t>(parseInteger(require(parsed, "--seed"), "--seed", 0, MAX_SEED));
    arguments.out = require(parsed, "--out");
    arguments.sets = parsed.sets;
    if (const auto *jobs = findOption(parsed, "--jobs"))
        arguments.jobs = static_cast<int>(parseInteger(*jobs, "--jobs", 1, MAX_JOBS));
    if (const auto *shard = findOption(parsed, "--shard"))
    {
        const auto slash = shard->find('/');
        if (slash == std::string::npos)
            throw world::InputError("--shard " + *shard + ": expected i/n, with 0 <= i < n");
        arguments.shard.count = static_cast<int>(parseInteger(shard->substr(slash + 1), "--shard", 1, MAX_SHARDS));
        arguments.shard.index = static_cast<int>(parseInteger(shard->substr(0, slash), "--shard", 0, MAX_SHARDS));
        if (arguments.shard.index >= arguments.shard.count)
            throw world::InputError("--shard " + *shard + ": expected i/n, with 0 <= i < n");
    }
    return arguments;
}

/** One setting: the scenario and closed-loop options that the --set pairs (plus the swept one) describe. */
EvalSetting makeSetting(const BatchArguments &arguments, const std::vector<std::string> &sets, const std::string &value,
                        const std::string &scenarioName)
{
    EvalOptions options;
    scenarios::ScenarioOptions scenarioOptions;
    scenarioOptions.seed = arguments.seed;
    applySets(sets, options, scenarioOptions);
    return EvalSetting{value, scenarios::ScenarioCatalog(dataDirectory()).load(scenarioName, scenarioOptions), options};
}

/** Runs the batch (or its shard), writes the files and prints the table. */
int runBatch(const BatchArguments &arguments, std::vector<EvalSetting> settings, const std::string &parameter,
             const char *command)
{
    const planners::PlannerRegistry registry = planners::PlannerRegistry::withDefaults();
    requireKnownPlanners(registry, arguments.planners);
    const TrialBatch batch(std::move(settings), arguments.planners, arguments.trials, arguments.seed, registry);
    batch.check(arguments.jobs);
    BatchFiles::checkOutput(arguments.out);
    for (const auto &setting : batch.settings())
        std::cerr << command << ": " << (setting.value.empty() ? "" : parameter + "=" + setting.value + ": ")
                  << setting.scenario.description << '\n';
    const auto jobs = batch.jobs(arguments.shard);
    const auto results = batch.run(jobs, arguments.jobs, &std::cerr);
    const auto rows = BatchFiles::write(arguments.out, parameter, batch, jobs, results);
    EvalReport::printTable(std::cout, rows);
    std::cerr << command << ": wrote " << arguments.out
              << "/runs.csv, summary.csv, summary_full.csv, runs_detail.csv, trajectories.csv, plans.csv, scenes.csv\n";
    return 0;
}

const std::set<std::string> BATCH_OPTIONS = {"--scenario", "--planner", "--trials", "--seed",
                                             "--set",      "--out",     "--jobs",   "--shard"};

int commandEval(const std::vector<std::string> &args)
{
    const BatchArguments arguments = parseBatchArguments(parseOptions(args, 1, BATCH_OPTIONS));
    std::vector<EvalSetting> settings;
    settings.push_back(makeSetting(arguments, arguments.sets, "", arguments.scenario));
    return runBatch(arguments, std::move(settings), "", "eval");
}

int commandSweep(const std::vector<std::string> &args)
{
    std::set<std::string> allowed = BATCH_OPTIONS;
    allowed.insert("--param");
    const ParsedOptions parsed = parseOptions(args, 1, allowed);
    const std::string param = require(parsed, "--param");
    const auto equals = param.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == param.size())
        throw world::InputError("--param " + param + ": expected NAME=V1,V2,...");
    const std::string name = param.substr(0, equals);
    const auto values = splitList(param.substr(equals + 1), "--param", true);
    // "scenario" sweeps over scenarios; any other name is a --set key.
    ParsedOptions withScenario = parsed;
    if (name == "scenario")
        withScenario.single.emplace("--scenario", values.front());
    const BatchArguments arguments = parseBatchArguments(withScenario);
    std::vector<EvalSetting> settings;
    for (const auto &value : values)
    {
        std::vector<std::string> sets = arguments.sets;
        if (name != "scenario")
            sets.push_back(name + "=" + value);
        settings.push_back(makeSetting(arguments, sets, value, name == "scenario" ? value : arguments.scenario));
    }
    return runBatch(arguments, std::move(settings), name, "sweep");
}

int commandMerge(const std::vector<std::string> &args)
{
    std::string out;
    std::vector<std::string> shards;
    for (std::size_t i = 1; i < args.size(); ++i)
    {
        if (args[i] == "--out")
        {
            if (i + 1 >= args.size())
                throw world::InputError("--out: needs a value");
            out = args[++i];
        }
        else if (args[i].rfind("--", 0) == 0)
            throw world::InputError(args[i] + ": unknown option (stplan merge --out DIR SHARD_DIR...)");
        else
            shards.push_back(args[i]);
    }
    if (out.empty())
        throw world::InputError("--out: missing (stplan merge --out DIR SHARD_DIR...)");
    const auto rows = BatchFiles::merge(shards, out);
    EvalReport::printTable(std::cout, rows);
    std::cerr << "merge: wrote " << out << " from " << shards.size() << " shards\n";
    return 0;
}

bool hasSet(const std::vector<std::string> &sets, const std::string &key)
{
    for (const auto &set : sets)
        if (set.rfind(key + "=", 0) == 0)
            return true;
    return false;
}

/** bench's settings from its options and --set pairs (the horizon only when it is set: its default depends on
    the scenario); the scenario's settings go into scenarioOptions. */
BenchmarkOptions readBenchmarkOptions(const ParsedOptions &parsed, scenarios::ScenarioOptions &scenarioOptions)
{
    for (const auto &row : EvalOptionTable::rows())
        if (row.closedLoopOnly && hasSet(parsed.sets, row.key))
            throw world::InputError(std::string("--set ") + row.key +
                                    ": a closed-loop setting, not used by stplan bench");
    BenchmarkOptions options;
    if (const auto *seed = findOption(parsed, "--seed"))
        options.seed = static_cast<std::uint64_t>(parseInteger(*seed, "--seed", 0, MAX_SEED));
    // OMPL's planners draw from RNGs seeded from this (0 is not a seed OMPL accepts).
    if (options.seed > 0)
        ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(options.seed));
    EvalOptions eval;
    scenarioOptions.seed = options.seed;
    applySets(parsed.sets, eval, scenarioOptions);
    options.goalTolerance = eval.goalTolerance;
    options.observationPeriod = eval.controlPeriod;
    options.oracle = eval.oracle;
    options.plannerParameters = eval.plannerParameters;
    if (hasSet(parsed.sets, "horizon"))
        options.horizon = eval.horizon;
    if (const auto *limit = findOption(parsed, "--time-limit"))
        options.timeLimit = parseNumberIn(*limit, "--time-limit", MIN_TIME_LIMIT, MAX_TIME_LIMIT);
    else if (hasSet(parsed.sets, "time_limit"))
        options.timeLimit = eval.timeLimit;
    if (!(options.timeLimit > 0.0))
        throw world::InputError("--time-limit: must be a positive number of seconds");
    if (const auto *at = findOption(parsed, "--at"))
        for (const auto &time : splitList(*at, "--at"))
            options.snapshotTimes.push_back(parseNumberIn(time, "--at", 0.0, BenchmarkRunner::MAX_SNAPSHOT_TIME));
    return options;
}

/** Runs per planner when --runs is not given: within a minute. OMPL checks the time limit every 0.1 s, and a run
    costs a little more than its limit. */
int defaultRuns(double timeLimit, std::size_t planners)
{
    const double perRun = std::ceil(timeLimit / 0.1 - 1e-9) * 0.1 + 0.05;
    const double budget = 45.0 / (static_cast<double>(planners) * perRun);
    return static_cast<int>(std::clamp(std::floor(budget), 1.0, 20.0));
}

void printBenchmarkTable(const std::vector<BenchmarkSummaryRow> &rows)
{
    std::cout << std::left << std::setw(28) << "planner" << std::right << std::setw(6) << "runs" << std::setw(9)
              << "solved" << std::setw(9) << "approx" << std::setw(12) << "mean_time_s" << std::setw(15)
              << "mean_arrival_s" << '\n';
    for (const auto &row : rows)
        std::cout << std::left << std::setw(28) << row.planner << std::right << std::setw(6) << row.runs << std::setw(9)
                  << row.solved << std::setw(9) << row.approximate << std::setw(12) << std::fixed
                  << std::setprecision(3) << row.meanTime << std::setw(15) << row.meanArrivalTime << '\n';
}

/** Runs the benchmark into OUT.tmp and renames it to OUT once the log is complete and every write succeeded.
    After each planner but the last, the log so far is saved into OUT.tmp (so that a planner that crashes the
    process takes no finished planner's runs with it). On a failure OUT.tmp goes, unless it holds such runs. */
std::vector<BenchmarkSummaryRow> writeBenchmarkLog(const BenchmarkRunner &runner,
                                                   const std::vector<std::string> &plannerNames, const std::string &out)
{
    const std::string partial = out + ".tmp";
    const std::string option = "--out " + out;
    if (std::filesystem::is_directory(out))
        throw world::InputError(option + ": is a folder, not a file");
    bool saved = false;
    try
    {
        detail::writeTextFile(partial, "", option);
        std::ostringstream log;
        auto rows = runner.run(plannerNames, log,
                               [&](const std::string &logSoFar)
                               {
                                   detail::writeTextFile(partial, logSoFar, option);
                                   saved = true;
                               });
        detail::writeTextFile(partial, log.str(), option);
        std::error_code error;
        std::filesystem::rename(partial, out, error);
        if (error)
            throw world::InputError(option + ": cannot rename " + partial + " to it");
        return rows;
    }
    catch (...)
    {
        std::error_code ignored;
        if (!saved)
            std::filesystem::remove(partial, ignored);
        throw;
    }
}

/** stplan bench: one-shot queries on scenario snapshots through OMPL's Benchmark (BenchmarkRunner). */
int commandBench(const std::vector<std::string> &args)
{
    const ParsedOptions parsed = parseOptions(
        args, 1, {"--scenario", "--planner", "--runs", "--time-limit", "--seed", "--at", "--set", "--out"});
    const std::string scenarioName = require(parsed, "--scenario");
    const auto plannerNames = splitList(require(parsed, "--planner"), "--planner", true);
    const std::string out = require(parsed, "--out");
    scenarios::ScenarioOptions scenarioOptions;
    BenchmarkOptions options = readBenchmarkOptions(parsed, scenarioOptions);

    const planners::PlannerRegistry registry = planners::PlannerRegistry::withDefaults();
    requireKnownPlanners(registry, plannerNames);
    const scenarios::Scenario scenario =
        scenarios::ScenarioCatalog(dataDirectory()).load(scenarioName, scenarioOptions);
    // A one-shot query must be able to reach the goal inside the time window: twice the straight-line time.
    if (!hasSet(parsed.sets, "horizon"))
    {
        options.horizon =
            std::max(5.0, 2.0 * (scenario.goal - scenario.start).cwiseAbs().maxCoeff() / scenario.limits.vMax);
        if (options.horizon > BenchmarkRunner::MAX_DEFAULT_HORIZON)
            throw world::InputError("--scenario " + scenarioName + ": bench's default horizon, twice the straight-line time "
                             "to the goal at v_max, is " + ompl::toString(options.horizon) + " s, more than " +
                             ompl::toString(BenchmarkRunner::MAX_DEFAULT_HORIZON) + " s; give one with --set horizon");
    }
    if (const auto *runs = findOption(parsed, "--runs"))
        options.runs = static_cast<int>(parseInteger(*runs, "--runs", 1, MAX_RUNS));
    else
        options.runs = defaultRuns(options.timeLimit, plannerNames.size());

    const BenchmarkRunner runner(scenario, registry, options);
    runner.check(plannerNames);
    std::cerr << "bench: " << scenario.description << "\nbench: " << options.runs << " runs per planner over "
              << runner.snapshotTimes().size() << " snapshots, " << options.timeLimit << " s per run\n";
    const auto rows = writeBenchmarkLog(runner, plannerNames, out);
    printBenchmarkTable(rows);
    std::cerr << "bench: wrote " << out << " (ompl_benchmark_statistics " << out << " -d FILE.db makes the Planner "
              << "Arena database)\n";
    if (options.timeLimit < 1.0)
        std::cerr << "bench: Planner Arena's Progress tab plots nothing for runs under 1 s; --time-limit 2 gives "
                     "RRT*, BIT* and the other optimizing planners' cost over time\n";
    return 0;
}
}  // namespace

int runCommandLine(const std::vector<std::string> &arguments)
{
    try
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        if (arguments.empty() || arguments[0] == "--help" || arguments[0] == "-h" || arguments[0] == "help")
        {
            std::cout << usage();
            return arguments.empty() ? 2 : 0;
        }
        const std::string &command = arguments[0];
        if (command == "planners")
            return commandPlanners(arguments);
        if (command == "eval")
            return commandEval(arguments);
        if (command == "sweep")
            return commandSweep(arguments);
        if (command == "merge")
            return commandMerge(arguments);
        if (command == "bench")
            return commandBench(arguments);
        throw world::InputError(command + ": unknown command (planners, eval, sweep, merge, bench)");
    }
    // The libraries name the setting or the unknown name; the tool adds how it was given: `--set KEY=VALUE`, and
    // `--KIND NAME` for a name of a kind (`--planner NAME`).
    catch (const world::SettingError &e)
    {
        std::cerr << "stplan: --set " << e.setting() << ": " << e.problem() << '\n';
        return 2;
    }
    catch (const world::UnknownNameError &e)
    {
        std::cerr << "stplan: --" << e.kind() << " " << e.name() << ": unknown " << e.kind() << " (known: " << e.known()
                  << ")\n";
        return 2;
    }
    catch (const world::InputError &e)
    {
        std::cerr << "stplan: " << e.what() << '\n';
        return 2;
    }
    catch (const std::exception &e)
    {
        std::cerr << "stplan: internal error: " << e.what() << '\n';
        return 1;
    }
}
}  // namespace stplan::benchmarks
