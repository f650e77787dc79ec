// stplan.evaluate: the closed-loop evaluation of `stplan eval` (TrialBatch), its trials returned as dicts with the
// columns of runs.csv instead of written to files.

#include <pybind11/stl.h>

#include <iostream>
#include <limits>
#include <numeric>
#include <optional>

#include "Bindings.h"
#include "Conversions.h"
#include "stplan/benchmarks/EvalReport.h"
#include "stplan/benchmarks/TrialBatch.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/world/Exception.h"

namespace stplan::python
{
namespace
{
using benchmarks::TrialResult;

/** The columns of runs.csv (docs/DESIGN.md Section 8.4), the keys of every dict evaluate() returns. */
const std::vector<std::string> RUNS_COLUMNS = {"planner",     "scenario",      "trial",         "seed",
                                               "start_time",  "success",       "outcome",       "time_cost",
                                               "path_length", "min_clearance", "mean_sq_accel", "mean_plan_ms",
                                               "p95_plan_ms", "mean_front_ms", "mean_back_ms"};

double mean(const std::vector<double> &values)
{
    return values.empty() ? 0.0 : std::accumulate(values.begin(), values.end(), 0.0) / values.size();
}

/** One trial as a dict: the runs.csv row (numbers unrounded, success a bool), and with details its planning
    calls' times and the executed path. */
py::dict trialDict(const TrialResult &r, bool details)
{
    py::dict row;
    row["planner"] = r.planner;
    row["scenario"] = r.scenario;
    row["trial"] = r.trial;
    row["seed"] = r.seed;
    row["start_time"] = r.startTime;
    row["success"] = r.success;
    row["outcome"] = benchmarks::outcomeName(r.outcome);
    row["time_cost"] = r.timeCost;
    row["path_length"] = r.pathLength;
    row["min_clearance"] = r.minClearance;
    row["mean_sq_accel"] = r.meanSquaredAcceleration;
    row["mean_plan_ms"] = mean(r.planMs);
    row["p95_plan_ms"] = benchmarks::EvalReport::quantile(r.planMs, 0.95);
    row["mean_front_ms"] = mean(r.frontMs);
    row["mean_back_ms"] = mean(r.backMs);
    if (details)
    {
        row["deadline_misses"] = r.deadlineMisses;
        row["plan_ms"] = r.planMs;
        row["front_ms"] = r.frontMs;
        row["back_ms"] = r.backMs;
        DoubleArray executed = newMatrix(r.executed.size(), 3);
        double *out = executed.mutable_data();
        for (const auto &waypoint : r.executed)
        {
            *out++ = waypoint.x();
            *out++ = waypoint.y();
            *out++ = waypoint.z();
        }
        row["executed"] = executed;
    }
    return row;
}

py::list evaluate(const py::object &scenarioValue, const py::object &plannersValue, const py::object &trialsValue,
                  const py::object &seedValue, const py::object &settings, const py::object &jobsValue, bool details,
                  bool progress)
{
    // The ranges of `stplan eval` (docs/DESIGN.md Section 8.1).
    const std::vector<std::string> plannerNames = toNameList(plannersValue, "planners");
    const int trials = static_cast<int>(toInteger(trialsValue, "trials", 1, 1000000));
    const auto seed =
        static_cast<std::uint64_t>(toInteger(seedValue, "seed", 0, std::numeric_limits<long long>::max()));
    const int jobs = static_cast<int>(toInteger(jobsValue, "jobs", 1, 256));
    benchmarks::EvalOptions options;
    scenarios::ScenarioOptions scenarioOptions;
    scenarioOptions.seed = seed;
    splitSettings(settingsMap(settings, "settings"), options, scenarioOptions);

    const auto registry = planners::PlannerRegistry::withDefaults();
    for (const auto &name : plannerNames)
        if (!registry.contains(name))
            registry.create(name, nullptr);  // throws the "unknown planner" error

    std::optional<scenarios::Scenario> scenario;
    if (py::isinstance<py::str>(scenarioValue))
    {
        // As `stplan eval --scenario NAME --seed S --set ...`: the scenario's keys go to the scenario.
        const std::string directory = dataDirectory();
        const py::gil_scoped_release release;
        scenario = scenarios::ScenarioCatalog(directory).load(scenarioValue.cast<std::string>(), scenarioOptions);
    }
    else
    {
        std::optional<scenarios::Scenario> unused;
        scenario = scenarioArgument(scenarioValue, unused);
        if (!scenarioOptions.overrides.empty())
            throw world::InputError(
                scenarioOptions.overrides.begin()->first +
                ": a scenario setting, and this scenario is already built (give it to load_scenario(), "
                "or pass the scenario by name)");
    }
    // Every planner with the parameters, before any trial: the messages name the planner and the parameter.
    {
        const ext::StateTimeSetup setup(scenario->world.boundary(), scenario->limits);
        for (const auto &name : plannerNames)
            createPlanner(registry, name, setup.getSpaceInformation(), options.plannerParameters);
    }

    std::vector<benchmarks::EvalSetting> evalSettings;
    evalSettings.push_back(benchmarks::EvalSetting{"", std::move(*scenario), options});
    const benchmarks::TrialBatch batch(std::move(evalSettings), plannerNames, trials, seed, registry);
    std::vector<TrialResult> results;
    {
        const py::gil_scoped_release release;
        batch.check(jobs);
        results = batch.run(batch.jobs(), jobs, progress ? &std::cerr : nullptr);
    }
    py::list rows;
    for (const auto &result : results)
        rows.append(trialDict(result, details));
    return rows;
}
}  // namespace

void defineEval(py::module_ &module)
{
    module.attr("RUNS_COLUMNS") = py::tuple(py::cast(RUNS_COLUMNS));
    module.def("evaluate", &evaluate, py::arg("scenario"), py::arg("planners"), py::kw_only(), py::arg("trials") = 10,
               py::arg("seed") = 1, py::arg("settings") = py::none(), py::arg("jobs") = 1, py::arg("details") = false,
               py::arg("progress") = false,
               "Runs the closed-loop evaluation of `stplan eval` and returns its trials as a list of dicts.\n\n"
               "scenario: a name or path (then settings may hold its keys, as --set does), or a Scenario.\n"
               "planners: a name, a comma-separated list ('ST,VO') or a list of names.\n"
               "trials, seed, jobs: as --trials, --seed, --jobs (trials run on `jobs` threads; the results do not\n"
               "  depend on it).\n"
               "settings: a dict of the --set keys: control_period, max_time, goal_tolerance, time_limit, horizon,\n"
               "  oracle, realtime, safety_margin, planned_velocity, 'planner.NAME' for a planner parameter, and the\n"
               "  scenario's keys (obstacles, v_max, ...) when the scenario is given by name.\n"
               "Returns one dict per trial, planner by planner, trial by trial, with the keys of runs.csv\n"
               "(RUNS_COLUMNS; numbers unrounded, success a bool). details=True adds deadline_misses, the\n"
               "planning calls' times plan_ms, front_ms, back_ms (lists, ms) and executed, an (n, 3) array of\n"
               "x, y, t. progress=True prints a progress line to stderr. No file is written. The GIL is released\n"
               "while the trials run. Raises ValueError for an unknown planner, parameter, key or value.");
}
}  // namespace stplan::python
