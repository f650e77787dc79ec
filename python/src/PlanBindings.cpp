// stplan.plan: one planning query with any registered planner, as one cycle of the closed loop (or one run of
// `stplan bench`) poses it, and stplan.Plan, its result.

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <vector>

#include "Bindings.h"
#include "Conversions.h"
#include "stplan/benchmarks/ClosedLoopRunner.h"
#include "stplan/benchmarks/EvalOptionTable.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/planners/wrappers/OptimizingPlanner.h"
#include "stplan/scenarios/InputLimits.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/ConstantVelocityPredictor.h"
#include "stplan/world/Exception.h"

namespace stplan::python
{
namespace
{
using benchmarks::EvalOptionTable;
using scenarios::Scenario;

/** The result of plan(). */
struct Plan
{
    std::string planner;
    double time{0.0};
    /** (n, 5): x, y, vx, vy, t. */
    DoubleArray path;
    /** exact, approximate or none. */
    std::string status;
    /** OMPL's word for the status ("Exact solution", "Timeout", "Invalid start", ...). */
    std::string omplStatus;
    double planningMs{0.0};
    double frontEndMs{0.0};
    double backEndMs{0.0};
};

/** What plan() computes without the GIL: the query's inputs, all C++. */
struct Query
{
    std::string planner;
    std::map<std::string, std::string> parameters;
    double time{0.0};
    Eigen::Vector2d start{0.0, 0.0};
    Eigen::Vector2d velocity{0.0, 0.0};
    Eigen::Vector2d goal{0.0, 0.0};
    double timeLimit{0.5};
    double horizon{5.0};
    double goalTolerance{0.3};
    double observationPeriod{0.1};
    bool oracle{false};
};

/** What the planning call returned, all C++ (copied into a Plan once the GIL is back). */
struct Answer
{
    std::vector<double> states;
    ompl::base::PlannerStatus status;
    double planningMs{0.0};
    double frontEndMs{0.0};
    double backEndMs{0.0};
};

Answer solve(const Scenario &scenario, const Query &query)
{
    const world::World &world = scenario.world;
    ext::StateTimeSetup::Options setupOptions;
    setupOptions.goalTolerance = query.goalTolerance;
    setupOptions.horizon = query.horizon;
    ext::StateTimeSetup setup(world.boundary(), scenario.limits, setupOptions);
    const auto registry = planners::PlannerRegistry::withDefaults();
    const ompl::base::PlannerPtr planner =
        createPlanner(registry, query.planner, setup.getSpaceInformation(), query.parameters);
    setup.setPlanner(planner);
    setup.getEnvironment()->setStaticObstacles(world.staticObstacles());
    // As the closed loop's cycle and `stplan bench`: the obstacles observed at t and predicted at constant
    // velocity, or their true future.
    setup.setObstacles(
        query.oracle ? world.groundTruthWindow(query.time, query.time + query.horizon + 1.0)
                     : world::ConstantVelocityPredictor().predict(world.observe(query.time, query.observationPeriod)));
    setup.setQuery(query.start, query.velocity, query.time, query.goal);
    planner->setProblemDefinition(setup.getProblemDefinition());

    Answer answer;
    const auto begin = std::chrono::steady_clock::now();
    answer.status = planner->solve(ompl::base::timedPlannerTerminationCondition(query.timeLimit));
    answer.planningMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
    const auto *optimizing = dynamic_cast<const planners::OptimizingPlanner *>(planner.get());
    answer.frontEndMs = optimizing != nullptr ? optimizing->getLastFrontEndMs() : answer.planningMs;
    answer.backEndMs = optimizing != nullptr ? optimizing->getLastBackEndMs() : 0.0;

    const auto pdef = setup.getProblemDefinition();
    const bool solved = answer.status == ompl::base::PlannerStatus::EXACT_SOLUTION ||
                        answer.status == ompl::base::PlannerStatus::APPROXIMATE_SOLUTION;
    if (solved && pdef->hasSolution())
    {
        const auto &path = *pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
        for (std::size_t i = 0; i < path.getStateCount(); ++i)
        {
            const auto *s = path.getState(i)->as<spaces::StateTimeSpace::StateType>();
            answer.states.insert(answer.states.end(), {s->x(), s->y(), s->vx(), s->vy(), s->time()});
        }
    }
    return answer;
}

/** A finite number from a Python argument, in [minimum, maximum] (unit for the message). */
double numberIn(const py::handle &value, const std::string &what, double minimum, double maximum,
                const std::string &unit)
{
    const double number = py::float_(py::reinterpret_borrow<py::object>(value));
    if (!(std::isfinite(number) && number >= minimum && number <= maximum))
        throw world::SettingError(what, "must be a number in [" + py::repr(py::float_(minimum)).cast<std::string>() +
                                            ", " + py::repr(py::float_(maximum)).cast<std::string>() + "] " + unit +
                                            ", got " + py::repr(value).cast<std::string>());
    return number;
}

Plan plan(const py::object &scenarioValue, const std::string &plannerName, const py::object &t, const py::object &start,
          const py::object &velocity, const py::object &goal, const py::object &parameters, double timeLimit,
          bool oracle, const py::object &horizon, double goalTolerance, double observationPeriod)
{
    std::optional<Scenario> loaded;
    const Scenario &scenario = scenarioArgument(scenarioValue, loaded);

    Query query;
    query.planner = plannerName;
    query.parameters = settingsMap(parameters, "parameters");
    query.start = start.is_none() ? scenario.start : toPoint(start, "start");
    query.velocity = toPoint(velocity, "velocity");
    query.goal = goal.is_none() ? scenario.goal : toPoint(goal, "goal");
    if (t.is_none())
    {
        // `stplan bench`'s first snapshot with seed 1: the start time of eval trial 0 (the start is clear then).
        const planners::PlannerRegistry none;
        query.time = benchmarks::ClosedLoopRunner(scenario, none, benchmarks::EvalOptions())
                         .drawStartTime(benchmarks::ClosedLoopRunner::trialSeed(1, 0));
    }
    else
        query.time = numberIn(t, "t", -scenarios::InputLimits::MAX_TIME, scenarios::InputLimits::MAX_TIME, "s");
    EvalOptionTable::checkRange("time_limit", timeLimit);
    EvalOptionTable::checkRange("goal_tolerance", goalTolerance);
    query.timeLimit = timeLimit;
    query.goalTolerance = goalTolerance;
    // The bench's window: twice the straight-line travel time, at least 5 s.
    query.horizon = horizon.is_none()
                        ? std::max(5.0, 2.0 * (query.goal - query.start).cwiseAbs().maxCoeff() / scenario.limits.vMax)
                        : py::float_(horizon).cast<double>();
    EvalOptionTable::checkRange("horizon", query.horizon);
    query.observationPeriod = numberIn(py::float_(observationPeriod), "observation_period", 1e-3, 3600.0, "s");
    query.oracle = oracle;

    Answer answer;
    {
        const py::gil_scoped_release release;
        answer = solve(scenario, query);
    }
    Plan result;
    result.planner = plannerName;
    result.time = query.time;
    result.path = newMatrix(answer.states.size() / 5, 5);
    std::copy(answer.states.begin(), answer.states.end(), result.path.mutable_data());
    result.status = answer.status == ompl::base::PlannerStatus::EXACT_SOLUTION && !answer.states.empty() ? "exact"
                    : answer.status == ompl::base::PlannerStatus::APPROXIMATE_SOLUTION && !answer.states.empty()
                        ? "approximate"
                        : "none";
    result.omplStatus = answer.status.asString();
    result.planningMs = answer.planningMs;
    result.frontEndMs = answer.frontEndMs;
    result.backEndMs = answer.backEndMs;
    return result;
}
}  // namespace

void definePlan(py::module_ &module)
{
    py::class_<Plan>(module, "Plan", "The result of plan(): the path, how it ended, and the planning time.")
        .def_readonly("planner", &Plan::planner, "The planner's name.")
        .def_readonly("time", &Plan::time, "The time the query was posed at, s.")
        .def_readonly("path", &Plan::path,
                      "The state-time path, an (n, 5) array of x, y, vx, vy, t (m, m/s, s); the first row is the\n"
                      "start state and t increases. Empty (0, 5) when status is 'none'.")
        .def_readonly("status", &Plan::status,
                      "'exact' (the path reaches the goal), 'approximate' (it gets as far as it could) or 'none'.")
        .def_readonly("ompl_status", &Plan::omplStatus,
                      "OMPL's planner status as text: 'Exact solution', 'Timeout', 'Invalid start', ...")
        .def_readonly("planning_ms", &Plan::planningMs, "Wall-clock time of the planning call, ms.")
        .def_readonly("front_end_ms", &Plan::frontEndMs,
                      "The front end's share of it, ms (an X+TESDF planner's X; the whole call otherwise).")
        .def_readonly("back_end_ms", &Plan::backEndMs,
                      "The Timed-ESDF back end's share of it, ms (0 for a planner without it).")
        .def(
            "__repr__",
            [](const Plan &p)
            {
                return "<stplan.Plan " + p.planner + " at t=" + py::repr(py::float_(p.time)).cast<std::string>() +
                       ": " + p.status + ", " + std::to_string(p.path.shape(0)) + " states, " +
                       py::repr(py::float_(std::round(p.planningMs * 100.0) / 100.0)).cast<std::string>() + " ms>";
            },
            "The planner, the time, the status, the number of states and the planning time.");

    module.def(
        "plan", &plan, py::arg("scenario"), py::arg("planner") = "ST", py::kw_only(), py::arg("t") = py::none(),
        py::arg("start") = py::none(), py::arg("velocity") = py::make_tuple(0.0, 0.0), py::arg("goal") = py::none(),
        py::arg("parameters") = py::none(), py::arg("time_limit") = 0.5, py::arg("oracle") = false,
        py::arg("horizon") = py::none(), py::arg("goal_tolerance") = 0.3, py::arg("observation_period") = 0.1,
        "Plans one query with a registered planner (see planners()) and returns a Plan.\n\n"
        "scenario: a Scenario, or a name or path (loaded with its defaults).\n"
        "planner: a registered name, e.g. 'ST', 'VO', 'RRTstar+TESDF'.\n"
        "t: the time of the query, s; default the first snapshot of `stplan bench` (trial 0's start time,\n"
        "  seed 1). start, velocity, goal: the robot's position and velocity at t and the goal (defaults: the\n"
        "  scenario's start, at rest, and its goal).\n"
        "parameters: a dict of the planner's parameters (as `--set planner.NAME=VALUE`; see\n"
        "  planner_parameters()).\n"
        "time_limit: the wall-clock budget, s. oracle: plan against the true future instead of the\n"
        "  constant-velocity prediction of the obstacles observed at t (velocities from t - observation_period).\n"
        "horizon: the space's time window after t, s (default max(5, 2 x straight travel time), as bench).\n"
        "goal_tolerance: the goal region's radius, m.\n"
        "The GIL is released while planning. Raises ValueError for an unknown planner, parameter or value.");
}
}  // namespace stplan::python
