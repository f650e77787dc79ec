#include "stplan/benchmarks/CommandLine.h"

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "stplan/benchmarks/ClosedLoopRunner.h"
#include "stplan/benchmarks/EvalReport.h"
#include "stplan/ompl_ext/ScenarioCatalog.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/spaces/Exception.h"

#ifndef STPLAN_DATA_DIR
#define STPLAN_DATA_DIR "data"
#endif

namespace stplan::benchmarks
{
namespace
{
const char *USAGE =
    "usage: stplan planners\n"
    "       stplan eval --scenario NAME --planner P1[,P2...] --trials N --seed S [--set key=value]... --out DIR\n"
    "\n"
    "NAME is sim, a sequence (students001, students003, crowds_zara01, crowds_zara02, crowds_zara03, biwi_eth,\n"
    "biwi_hotel), or a path to an ETH/UCY-layout dataset or a .yaml scenario. --set keys: control_period,\n"
    "max_time, goal_tolerance, time_limit, horizon, oracle; planner.PARAM for a planner parameter; scenario keys\n"
    "(sim: obstacles, speed_min, speed_max, safe_distance, v_max, size, duration; sequences: period,\n"
    "safe_distance, v_max).\n";

std::string dataDirectory()
{
    if (const char *env = std::getenv("STPLAN_DATA_DIR"))
        return env;
    return STPLAN_DATA_DIR;
}

std::vector<std::string> splitList(const std::string &text, const std::string &option)
{
    std::vector<std::string> items;
    std::stringstream stream(text);
    std::string item;
    while (std::getline(stream, item, ','))
    {
        if (item.empty())
            throw InputError(option + " " + text + ": empty name in the list");
        items.push_back(item);
    }
    if (items.empty())
        throw InputError(option + ": needs at least one name");
    return items;
}

double parseNumber(const std::string &text, const std::string &option)
{
    char *end = nullptr;
    errno = 0;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value))
        throw InputError(option + " " + text + ": not a finite number");
    return value;
}

long long parseInteger(const std::string &text, const std::string &option, long long minimum)
{
    char *end = nullptr;
    errno = 0;
    const long long value = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
        throw InputError(option + " " + text + ": not a whole number");
    if (value < minimum)
        throw InputError(option + " " + text + ": must be at least " + std::to_string(minimum));
    return value;
}

bool parseBool(const std::string &text, const std::string &option)
{
    if (text == "true" || text == "1" || text == "yes")
        return true;
    if (text == "false" || text == "0" || text == "no")
        return false;
    throw InputError(option + " " + text + ": must be true or false");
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
            throw InputError(name + ": unknown option (see stplan --help)");
        if (i + 1 >= args.size())
            throw InputError(name + ": needs a value");
        const std::string &value = args[++i];
        if (name == "--set")
            parsed.sets.push_back(value);
        else if (!parsed.single.emplace(name, value).second)
            throw InputError(name + ": given twice");
    }
    return parsed;
}

std::string require(const ParsedOptions &parsed, const std::string &name)
{
    const auto it = parsed.single.find(name);
    if (it == parsed.single.end())
        throw InputError(name + ": missing (see stplan --help)");
    return it->second;
}

/** Sorts the --set key=value pairs into runner, planner and scenario settings. */
void applySets(const std::vector<std::string> &sets, EvalOptions &eval, ext::ScenarioOptions &scenario)
{
    for (const auto &set : sets)
    {
        const auto equals = set.find('=');
        if (equals == std::string::npos || equals == 0)
            throw InputError("--set " + set + ": expected key=value");
        const std::string key = set.substr(0, equals);
        const std::string value = set.substr(equals + 1);
        const std::string option = "--set " + key;
        if (key.rfind("planner.", 0) == 0)
        {
            if (key.size() == 8)
                throw InputError(option + ": needs a parameter name after planner.");
            eval.plannerParameters[key.substr(8)] = value;
        }
        else if (key == "control_period")
            eval.controlPeriod = parseNumber(value, option);
        else if (key == "max_time")
            eval.maxTime = parseNumber(value, option);
        else if (key == "goal_tolerance")
            eval.goalTolerance = parseNumber(value, option);
        else if (key == "time_limit")
            eval.timeLimit = parseNumber(value, option);
        else if (key == "horizon")
            eval.horizon = parseNumber(value, option);
        else if (key == "oracle")
            eval.oracle = parseBool(value, option);
        else
            scenario.overrides[key] = value;  // checked by the scenario that reads it
    }
}

int commandPlanners()
{
    for (const auto &name : planners::PlannerRegistry::withDefaults().names())
        std::cout << name << '\n';
    return 0;
}

int commandEval(const std::vector<std::string> &args)
{
    const ParsedOptions parsed =
        parseOptions(args, 1, {"--scenario", "--planner", "--trials", "--seed", "--set", "--out"});
    const std::string scenarioName = require(parsed, "--scenario");
    const auto plannerNames = splitList(require(parsed, "--planner"), "--planner");
    const int trials = static_cast<int>(parseInteger(require(parsed, "--trials"), "--trials", 1));
    const auto seed = static_cast<std::uint64_t>(parseInteger(require(parsed, "--seed"), "--seed", 0));
    const std::string out = require(parsed, "--out");

    EvalOptions evalOptions;
    ext::ScenarioOptions scenarioOptions;
    scenarioOptions.seed = seed;
    applySets(parsed.sets, evalOptions, scenarioOptions);

    const planners::PlannerRegistry registry = planners::PlannerRegistry::withDefaults();
    for (const auto &name : plannerNames)
        if (!registry.contains(name))
            registry.create(name, nullptr);  // throws the one-line "unknown planner" error before any work

    const ext::ScenarioCatalog catalog(dataDirectory());
    const ext::Scenario scenario = catalog.load(scenarioName, scenarioOptions);
    const ClosedLoopRunner runner(scenario, registry, evalOptions);
    for (const auto &name : plannerNames)
        runner.checkPlanner(name);

    std::error_code error;
    std::filesystem::create_directories(out, error);
    if (error)
        throw InputError("--out " + out + ": cannot create the directory (" + error.message() + ")");

    std::cerr << "eval: " << scenario.description << '\n';
    std::vector<TrialResult> results;
    for (const auto &name : plannerNames)
        for (int trial = 0; trial < trials; ++trial)
        {
            results.push_back(runner.runTrial(name, trial, seed));
            std::cerr << "\reval: " << name << " on " << scenario.name << ": trial " << trial + 1 << "/" << trials
                      << " (" << outcomeName(results.back().outcome) << ")      " << std::flush;
        }
    std::cerr << '\n';

    const auto rows = EvalReport::summarise(results);
    const auto write = [&](const std::string &file, auto &&writer)
    {
        const std::string path = (std::filesystem::path(out) / file).string();
        std::ofstream stream(path);
        if (!stream)
            throw InputError("--out " + out + ": cannot write " + path);
        writer(stream);
    };
    write("runs.csv", [&](std::ostream &s) { EvalReport::writeRuns(s, results); });
    write("summary.csv", [&](std::ostream &s) { EvalReport::writeSummary(s, rows); });
    write("trajectories.csv", [&](std::ostream &s) { EvalReport::writeTrajectories(s, results); });
    EvalReport::printTable(std::cout, rows);
    std::cerr << "eval: wrote " << out << "/runs.csv, summary.csv, trajectories.csv\n";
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
            std::cout << USAGE;
            return arguments.empty() ? 2 : 0;
        }
        const std::string &command = arguments[0];
        if (command == "planners")
            return commandPlanners();
        if (command == "eval")
            return commandEval(arguments);
        throw InputError(command + ": unknown command (planners, eval)");
    }
    catch (const InputError &e)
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
