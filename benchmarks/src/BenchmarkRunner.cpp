#include "stplan/benchmarks/BenchmarkRunner.h"

#include <ompl/config.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/String.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>

#include "ConfiguredPlanner.h"
#include "ProgressLine.h"
#include "stplan/benchmarks/ClosedLoopRunner.h"
#include "stplan/benchmarks/EvalOptionTable.h"
#include "stplan/ompl_ext/StateTimeMotionValidator.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/planners/wrappers/OptimizingPlanner.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/ConstantVelocityPredictor.h"
#include "stplan/world/Exception.h"

namespace stplan::benchmarks
{
namespace
{
using spaces::StateTimeSpace;

/** A number for the log, or the empty string (NULL in the database) when it is not finite. */
std::string real(double value)
{
    return std::isfinite(value) ? ompl::toString(value) : std::string();
}

std::string oneToken(std::string text)
{
    std::replace_if(
        text.begin(), text.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }, '_');
    return text.empty() ? "stplan" : text;
}

void requirePositive(double value, const char *option)
{
    if (!std::isfinite(value) || value <= 0.0)
        throw world::InputError(std::string(option) + ": must be a positive number");
}

void addExperimentParameters(ompl::tools::Benchmark &benchmark, const scenarios::Scenario &scenario,
                             const BenchmarkOptions &options, std::size_t snapshots)
{
    benchmark.addExperimentParameter("scenario", "TEXT", oneToken(scenario.name));
    benchmark.addExperimentParameter("snapshots", "INTEGER", std::to_string(snapshots));
    benchmark.addExperimentParameter("scenario_seed", "INTEGER", std::to_string(options.seed));
    benchmark.addExperimentParameter("horizon", "REAL", ompl::toString(options.horizon));
    benchmark.addExperimentParameter("goal_tolerance", "REAL", ompl::toString(options.goalTolerance));
    benchmark.addExperimentParameter("v_max", "REAL", ompl::toString(scenario.limits.vMax));
    benchmark.addExperimentParameter("safe_distance", "REAL", ompl::toString(scenario.limits.safeDistance));
    benchmark.addExperimentParameter("oracle", "BOOLEAN", options.oracle ? "1" : "0");
}

/** The run properties of the query: which snapshot it was, and the planner's front-end and back-end times (a
    planner without that split is all front end). */
void addSnapshotProperties(const ompl::base::PlannerPtr &planner, std::size_t snapshot, double t,
                           ompl::tools::Benchmark::RunProperties &run)
{
    planners::OptimizingPlanner::addRunProperties(planner, run);
    run["snapshot INTEGER"] = std::to_string(snapshot);
    run["snapshot_time_s REAL"] = ompl::toString(t);
    if (run.count("front_end_time_s REAL") == 0)
    {
        run["front_end_time_s REAL"] = run["time REAL"];
        run["back_end_time_s REAL"] = "0";
    }
}

/** The run properties of the returned path: its metric length; its minimum clearance (distance minus the safe
    distance, m; negative inside a disc) from the predicted obstacles (through the motion validator), from the true
    motion of the obstacles the planner was given, from every true obstacle, including those that appear later, and
    from every true obstacle over the path's first second (FIRST_SECOND); and, for an exact solution, its arrival time
   after the snapshot time t. */
/** How much of a path true_min_clearance_1s_m looks at, s. */
constexpr double FIRST_SECOND = 1.0;

void addPathProperties(const ext::StateTimeSetup &setup, const ext::StateTimeMotionValidator *validator,
                       const world::World &world, double t, ompl::tools::Benchmark::RunProperties &run)
{
    double length = 0.0;
    double clearance = std::numeric_limits<double>::infinity();
    double seenClearance = std::numeric_limits<double>::infinity();
    double trueClearance = std::numeric_limits<double>::infinity();
    double firstSecondClearance = std::numeric_limits<double>::infinity();
    double arrival = std::numeric_limits<double>::quiet_NaN();
    if (setup.haveSolutionPath())
    {
        const auto &path = setup.getSolutionPath();
        const auto &truth = world.groundTruth();
        std::set<int> seen;  // the obstacles the planner was given (predicted, or the oracle's true window)
        for (const auto &track : setup.getEnvironment()->obstacles().tracks())
            seen.insert(track.id());
        world::MovingObstacles seenTruth;
        for (const auto &track : truth.tracks())
            if (seen.count(track.id()) != 0)
                seenTruth.add(track);
        for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
        {
            const auto *a = path.getState(i)->as<StateTimeSpace::StateType>();
            const auto *b = path.getState(i + 1)->as<StateTimeSpace::StateType>();
            length += (b->position() - a->position()).norm();
            if (validator)
                clearance = std::min(clearance, validator->minimumClearance(a, b));
            const double polygons = world.staticObstacles().minimumClearance(a->position(), b->position());
            seenClearance =
                std::min({seenClearance, seenTruth.minimumClearance(a->position(), a->time(), b->position(), b->time()),
                          polygons});
            const double segment =
                std::min(truth.minimumClearance(a->position(), a->time(), b->position(), b->time()), polygons);
            trueClearance = std::min(trueClearance, segment);
            // The first second: what a closed loop executes of this plan, at most, before it has replanned ten times
            // (a segment inside it counts whole; the one across its end up to the end).
            const double until = t + FIRST_SECOND;
            if (b->time() <= until)
                firstSecondClearance = std::min(firstSecondClearance, segment);
            else if (a->time() < until)
            {
                const double share = (until - a->time()) / (b->time() - a->time());
                const Eigen::Vector2d pb = a->position() + share * (b->position() - a->position());
                firstSecondClearance =
                    std::min({firstSecondClearance, truth.minimumClearance(a->position(), a->time(), pb, until),
                              world.staticObstacles().minimumClearance(a->position(), pb)});
            }
        }
        if (setup.haveExactSolutionPath())
            arrival = path.getState(path.getStateCount() - 1)->as<StateTimeSpace::StateType>()->time() - t;
    }
    run["path_length_m REAL"] = real(length);
    run["min_clearance_m REAL"] = real(clearance);
    run["true_min_clearance_m REAL"] = real(seenClearance);
    run["true_min_clearance_all_m REAL"] = real(trueClearance);
    run["true_min_clearance_1s_m REAL"] = real(firstSecondClearance);
    run["arrival_time_s REAL"] = real(arrival);
}

/** OMPL's log text of an experiment. Debian's OMPL writes "OMPL version " with an empty version: the real one goes
    in the first line. OMPL writes only its own recorded experiment, so a partial experiment is written through a
    Benchmark that holds a copy of it. */
class ExperimentLog : public ompl::tools::Benchmark
{
public:
    ExperimentLog(ompl::geometric::SimpleSetup &setup, const CompleteExperiment &experiment) : Benchmark(setup)
    {
        exp_ = experiment;
    }

    std::string text() const
    {
        std::ostringstream buffer;
        if (!saveResultsToStream(buffer))
            throw world::Exception("bench: OMPL's Benchmark recorded no data");
        const std::string log = buffer.str();
        const std::size_t endOfLine = log.find('\n');
        return BenchmarkRunner::omplVersionLine() + log.substr(endOfLine == std::string::npos ? log.size() : endOfLine);
    }
};

/** The log of the first `finished` planners of the benchmark's recorded experiment. */
std::string partialLog(ompl::geometric::SimpleSetup &setup, const ompl::tools::Benchmark &benchmark,
                       std::size_t finished)
{
    auto experiment = benchmark.getRecordedExperimentData();
    experiment.planners.resize(std::min(finished, experiment.planners.size()));
    return ExperimentLog(setup, experiment).text();
}

/** One planner's summary line from the runs that OMPL's Benchmark recorded. */
BenchmarkSummaryRow summarise(const ompl::tools::Benchmark::PlannerExperiment &experiment)
{
    BenchmarkSummaryRow row;
    row.planner = experiment.name;
    for (const auto &r : experiment.runs)
    {
        ++row.runs;
        const auto value = [&r](const std::string &key)
        {
            const auto it = r.find(key);
            return it == r.end() ? std::string() : it->second;
        };
        const bool solved = value("solved BOOLEAN") == "1";
        row.solved += solved ? 1 : 0;
        row.approximate += !solved && value("approximate solution BOOLEAN") == "1" ? 1 : 0;
        row.meanTime += std::stod(value("time REAL").empty() ? "0" : value("time REAL"));
        if (solved && !value("arrival_time_s REAL").empty())
            row.meanArrivalTime += std::stod(value("arrival_time_s REAL"));
    }
    if (row.runs > 0)
        row.meanTime /= row.runs;
    if (row.solved > 0)
        row.meanArrivalTime /= row.solved;
    return row;
}
}  // namespace

std::string BenchmarkRunner::omplVersionLine()
{
    return "OMPL version " + std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
           std::to_string(OMPL_PATCH_VERSION);
}

BenchmarkRunner::BenchmarkRunner(const scenarios::Scenario &scenario, const planners::PlannerRegistry &registry,
                                 BenchmarkOptions options)
    : scenario_(scenario), registry_(registry), options_(std::move(options))
{
    if (options_.runs < 1)
        throw world::InputError("--runs: must be at least 1");
    requirePositive(options_.timeLimit, "--time-limit");
    if (static_cast<double>(options_.runs) * options_.timeLimit > MAX_PLANNER_SECONDS)
        throw world::InputError("--runs " + std::to_string(options_.runs) + ": " + std::to_string(options_.runs) +
                         " runs x --time-limit " + ompl::toString(options_.timeLimit) + " s is more than " +
                         ompl::toString(MAX_PLANNER_SECONDS) + " s per planner");
    requirePositive(options_.memoryLimit, "memory limit");
    EvalOptionTable::checkRange("horizon", options_.horizon);
    EvalOptionTable::checkRange("control_period", options_.observationPeriod);
    EvalOptionTable::checkRange("goal_tolerance", options_.goalTolerance);
    snapshotTimes_ = options_.snapshotTimes;
    if (snapshotTimes_.empty())
    {
        // The start times of eval trials 0..runs-1 with the same seed: the bench queries are the situations the
        // closed loop starts from.
        const planners::PlannerRegistry none;
        const ClosedLoopRunner trials(scenario_, none, EvalOptions());
        for (int k = 0; k < options_.runs; ++k)
            snapshotTimes_.push_back(trials.drawStartTime(ClosedLoopRunner::trialSeed(options_.seed, k)));
    }
    for (const double t : snapshotTimes_)
        if (!(t >= 0.0 && t <= MAX_SNAPSHOT_TIME))
            throw world::InputError("--at " + ompl::toString(t) + ": must be in [0, 1000000]");
    for (const double t : snapshotTimes_)
        if (scenario_.world.groundTruth().clearance(scenario_.start, t) < 0.0)
            throw world::InputError("--at " + ompl::toString(t) + ": not a time at which the start of scenario " +
                                    scenario_.name + " is clear");
}

void BenchmarkRunner::check(const std::vector<std::string> &plannerNames) const
{
    if (plannerNames.empty())
        throw world::InputError("--planner: needs at least one name");
    const ext::StateTimeSetup setup(scenario_.world.boundary(), scenario_.limits);
    const auto si = setup.getSpaceInformation();
    // Parameters may belong to some of the planners only, but each must belong to one of them.
    for (const auto &[name, value] : options_.plannerParameters)
    {
        bool known = false;
        for (const auto &plannerName : plannerNames)
            known = known || registry_.create(plannerName, si)->params().hasParam(name);
        if (!known)
            throw world::InputError("--set planner." + name + "=" + value +
                                    ": none of the planners has such a parameter");
    }
    for (const auto &plannerName : plannerNames)
        detail::createConfiguredPlanner(registry_, plannerName, si, options_.plannerParameters,
                                        detail::UndeclaredParameter::SKIP);
}

namespace
{
/** OMPL's request for the options' runs: their time and memory limits, no progress display of OMPL's own (stplan
    writes its own line), no console capture and no simplification (the planners' paths as they return them). */
ompl::tools::Benchmark::Request benchmarkRequest(const BenchmarkOptions &options)
{
    ompl::tools::Benchmark::Request request(options.timeLimit, options.memoryLimit,
                                            static_cast<unsigned int>(options.runs));
    request.displayProgress = false;
    request.saveConsoleOutput = false;
    request.simplify = false;
    return request;
}
}  // namespace

std::vector<BenchmarkSummaryRow> BenchmarkRunner::run(const std::vector<std::string> &plannerNames, std::ostream &log,
                                                      const Checkpoint &checkpoint) const
{
    check(plannerNames);
    ext::StateTimeSetup::Options setupOptions;
    setupOptions.goalTolerance = options_.goalTolerance;
    setupOptions.horizon = options_.horizon;
    ext::StateTimeSetup setup(scenario_.world.boundary(), scenario_.limits, setupOptions);
    const auto si = setup.getSpaceInformation();
    // Static polygons are part of the map: the planners know them as they are.
    setup.getEnvironment()->setStaticObstacles(scenario_.world.staticObstacles());

    std::vector<ompl::base::PlannerPtr> planners;
    for (const auto &plannerName : plannerNames)
        planners.push_back(detail::createConfiguredPlanner(registry_, plannerName, si, options_.plannerParameters,
                                                           detail::UndeclaredParameter::SKIP));

    const world::ConstantVelocityPredictor predictor;
    const auto applySnapshot = [&](std::size_t k)
    {
        const double t = snapshotTimes_[k % snapshotTimes_.size()];
        if (options_.oracle)
            setup.setObstacles(scenario_.world.groundTruthWindow(t, t + options_.horizon + 1.0));
        else
            setup.setObstacles(predictor.predict(scenario_.world.observe(t, options_.observationPeriod)));
        setup.setQuery(scenario_.start, Eigen::Vector2d::Zero(), t, scenario_.goal);
    };
    applySnapshot(0);
    setup.setPlanner(planners.front());

    ompl::tools::Benchmark benchmark(setup, oneToken(scenario_.name));
    addExperimentParameters(benchmark, scenario_, options_, snapshotTimes_.size());
    for (const auto &planner : planners)
        benchmark.addPlanner(planner);

    std::size_t runIndex = 0;
    std::size_t plannersStarted = 0;
    std::string activePlanner;
    detail::ProgressLine progress(&std::cerr, detail::stderrIsTerminal());
    benchmark.setPlannerSwitchEvent(
        [&](const ompl::base::PlannerPtr &planner)
        {
            if (plannersStarted > 0 && checkpoint)
                checkpoint(partialLog(setup, benchmark, plannersStarted));
            ++plannersStarted;
            runIndex = 0;
            activePlanner = planner->getName();
        });
    benchmark.setPreRunEvent(
        [&](const ompl::base::PlannerPtr &planner)
        {
            applySnapshot(runIndex);
            planner->setProblemDefinition(setup.getProblemDefinition());
            progress.update("bench: " + activePlanner + " run " + std::to_string(runIndex + 1) + "/" +
                                std::to_string(options_.runs),
                            false);
        });
    const auto validator = std::dynamic_pointer_cast<ext::StateTimeMotionValidator>(si->getMotionValidator());
    benchmark.setPostRunEvent(
        [&](const ompl::base::PlannerPtr &planner, ompl::tools::Benchmark::RunProperties &run)
        {
            const std::size_t k = runIndex % snapshotTimes_.size();
            addSnapshotProperties(planner, k, snapshotTimes_[k], run);
            addPathProperties(setup, validator.get(), scenario_.world, snapshotTimes_[k], run);
            ++runIndex;
        });

    benchmark.benchmark(benchmarkRequest(options_));
    progress.finish();

    log << ExperimentLog(setup, benchmark.getRecordedExperimentData()).text();
    std::vector<BenchmarkSummaryRow> rows;
    for (const auto &experiment : benchmark.getRecordedExperimentData().planners)
        rows.push_back(summarise(experiment));
    return rows;
}
}  // namespace stplan::benchmarks
