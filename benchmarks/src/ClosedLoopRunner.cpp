#include "stplan/benchmarks/ClosedLoopRunner.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "stplan/ompl_ext/ConstantVelocityPredictor.h"
#include "stplan/ompl_ext/RelativeMotion.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/optimization/SupportTrajectory.h"
#include "stplan/planners/OptimizingPlanner.h"
#include "stplan/spaces/Exception.h"
#include "stplan/spaces/StateTimeSpace.h"

namespace stplan::benchmarks
{
namespace
{
using spaces::StateTimeSpace;

std::uint64_t splitMix64(std::uint64_t &state)
{
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

double uniform01(std::uint64_t &state)
{
    return static_cast<double>(splitMix64(state) >> 11) * 0x1.0p-53;
}

void requirePositive(double value, const char *key)
{
    if (!std::isfinite(value) || value <= 0.0)
        throw InputError(std::string("--set ") + key + ": must be a positive number");
}

/** A waypoint of the executed motion. */
struct Waypoint
{
    Eigen::Vector2d position;
    double time;
};

}  // namespace

const char *outcomeName(Outcome outcome)
{
    switch (outcome)
    {
        case Outcome::GOAL:
            return "goal";
        case Outcome::COLLISION:
            return "collision";
        case Outcome::TIMEOUT:
            return "timeout";
        case Outcome::PLANNER_FAILURE:
            return "planner_failure";
    }
    return "unknown";
}

ClosedLoopRunner::ClosedLoopRunner(const scenarios::Scenario &scenario, const planners::PlannerRegistry &registry,
                                   EvalOptions options)
    : scenario_(scenario), registry_(registry), options_(std::move(options))
{
    requirePositive(options_.controlPeriod, "control_period");
    requirePositive(options_.maxTime, "max_time");
    requirePositive(options_.timeLimit, "time_limit");
    requirePositive(options_.horizon, "horizon");
    if (!std::isfinite(options_.goalTolerance) || options_.goalTolerance < 0.0)
        throw InputError("--set goal_tolerance: must be a non-negative number");
    if (!std::isfinite(options_.safetyMargin) || options_.safetyMargin < 0.0)
        throw InputError("--set safety_margin: must be a non-negative number");
}

std::uint64_t ClosedLoopRunner::trialSeed(std::uint64_t seed, int trial)
{
    std::uint64_t state = seed * 0x100000001b3ULL + static_cast<std::uint64_t>(trial);
    return splitMix64(state);
}

double ClosedLoopRunner::drawStartTime(std::uint64_t trialSeed) const
{
    return drawStartTime(trialSeed, scenario_.world);
}

double ClosedLoopRunner::drawStartTime(std::uint64_t trialSeed, const ext::World &world) const
{
    std::uint64_t state = trialSeed;
    const double begin = scenario_.trialTimeBegin;
    const double end = std::max(begin, scenario_.trialTimeEnd);
    const auto &truth = world.groundTruth();
    for (int attempt = 0; attempt < 10000; ++attempt)
    {
        const double t = begin + uniform01(state) * (end - begin);
        if (truth.clearance(scenario_.start, t) >= 0.0)
            return t;
    }
    throw InputError("scenario " + scenario_.name +
                     ": no trial start time found with the start clear of every obstacle");
}

ompl::base::PlannerPtr ClosedLoopRunner::makePlanner(const std::string &plannerName,
                                                     const ompl::base::SpaceInformationPtr &si) const
{
    ompl::base::PlannerPtr planner = registry_.create(plannerName, si);
    for (const auto &[name, value] : options_.plannerParameters)
    {
        const std::string option = "--set planner." + name + "=" + value;
        if (!planner->params().hasParam(name))
            throw InputError(option + ": " + plannerName + " has no such parameter");
        try
        {
            if (!planner->params().setParam(name, value))
                throw InputError(option + ": not a valid value");
        }
        catch (const InputError &)
        {
            throw;
        }
        catch (const std::exception &e)
        {
            throw InputError(option + ": " + e.what());
        }
    }
    return planner;
}

void ClosedLoopRunner::checkPlanner(const std::string &plannerName) const
{
    ext::StateTimeSetup setup(scenario_.world.boundary(), scenario_.limits);
    makePlanner(plannerName, setup.getSpaceInformation());
}

TrialResult ClosedLoopRunner::runTrial(const std::string &plannerName, int trial, std::uint64_t seed) const
{
    TrialResult result;
    result.planner = plannerName;
    result.scenario = scenario_.name;
    result.trial = trial;
    result.seed = trialSeed(seed, trial);
    std::optional<ext::World> drawnWorld;
    if (scenario_.trialWorld)
        drawnWorld = scenario_.trialWorld(result.seed);
    const ext::World &world = drawnWorld ? *drawnWorld : scenario_.world;
    result.startTime = drawStartTime(result.seed, world);

    ext::StateTimeSetup::Options setupOptions;
    setupOptions.goalTolerance = options_.goalTolerance;
    setupOptions.horizon = options_.horizon;
    ext::StateTimeSetup setup(world.boundary(), scenario_.limits, setupOptions);
    ompl::base::PlannerPtr planner = makePlanner(plannerName, setup.getSpaceInformation());
    setup.setPlanner(planner);
    // Static polygons are part of the map: the planner knows them as they are, and they are scored below.
    setup.getEnvironment()->setStaticObstacles(world.staticObstacles());
    const auto &staticObstacles = world.staticObstacles();
    const auto *optimizing = dynamic_cast<const planners::OptimizingPlanner *>(planner.get());

    const auto &truth = world.groundTruth();
    const auto &boundary = world.boundary();
    const ext::ConstantVelocityPredictor predictor;
    const Eigen::Vector2d goal = scenario_.goal;
    const double t0 = result.startTime;
    const double deadline = t0 + options_.maxTime;

    Eigen::Vector2d position = scenario_.start;
    Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
    double t = t0;
    double sumSquaredAcceleration = 0.0;
    Eigen::Vector2d previousCycleVelocity = Eigen::Vector2d::Zero();  // the robot starts at rest
    int cycles = 0;
    result.minClearance = std::numeric_limits<double>::infinity();
    result.executed.emplace_back(position.x(), position.y(), t);
    bool finished = false;
    std::unique_ptr<ompl::geometric::PathGeometric> currentPlan;

    while (!finished)
    {
        if ((position - goal).norm() <= options_.goalTolerance)
        {
            result.success = true;
            result.outcome = Outcome::GOAL;
            break;
        }
        if (t >= deadline - 1e-9)
        {
            result.outcome = Outcome::TIMEOUT;
            break;
        }

        // Observe and predict.
        ext::MovingObstacles believed = options_.oracle ? world.groundTruthWindow(t, deadline + options_.horizon)
                                                        : predictor.predict(world.observe(t, options_.controlPeriod));
        if (options_.safetyMargin > 0.0)
            for (auto &track : believed.tracks())
            {
                // The margin never puts the robot inside a disc it is outside of now: near obstacles get less.
                Eigen::Vector2d now;
                const double slack =
                    track.positionAt(t, &now) ? (position - now).norm() - track.radius() - 1e-6 : options_.safetyMargin;
                const double margin = std::clamp(slack, 0.0, options_.safetyMargin);
                if (margin > 0.0)
                    track.setRadius(track.radius() + margin);
            }
        setup.setObstacles(std::move(believed));
        setup.setQuery(position, velocity, t, goal);

        // Plan.
        const auto begin = std::chrono::steady_clock::now();
        planner->clear();
        planner->setProblemDefinition(setup.getProblemDefinition());
        const ompl::base::PlannerStatus status =
            planner->solve(ompl::base::timedPlannerTerminationCondition(options_.timeLimit));
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
        result.planMs.push_back(ms);
        // An X+TESDF planner reports its own split; any other planner is all front end.
        result.frontMs.push_back(optimizing != nullptr ? optimizing->getLastFrontEndMs() : ms);
        result.backMs.push_back(optimizing != nullptr ? optimizing->getLastBackEndMs() : 0.0);

        const auto pdef = setup.getProblemDefinition();
        const bool hasPath = (status == ompl::base::PlannerStatus::EXACT_SOLUTION ||
                              status == ompl::base::PlannerStatus::APPROXIMATE_SOLUTION) &&
                             pdef->hasSolution();
        // Deadline semantics: a plan that came later than the control period is not used; the robot goes on
        // executing the plan it has (holding its position once that plan ends).
        const bool late = options_.realtime && ms > 1e3 * options_.controlPeriod && currentPlan != nullptr;
        if (late)
            ++result.deadlineMisses;
        else if (hasPath)
            currentPlan = std::make_unique<ompl::geometric::PathGeometric>(
                *pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>());
        else
        {
            result.outcome = Outcome::PLANNER_FAILURE;
            break;
        }
        const auto &path = *currentPlan;

        // Execute one control period: the breakpoints are the path's waypoints inside it and its end.
        const double cycleEnd = std::min(t + options_.controlPeriod, deadline);
        std::vector<Waypoint> targets;
        for (std::size_t i = 0; i < path.getStateCount(); ++i)
        {
            const double ti = path.getState(i)->as<StateTimeSpace::StateType>()->time();
            if (ti > t + 1e-12 && ti < cycleEnd - 1e-12)
                targets.push_back({optimization::SupportTrajectory::positionAt(path, ti), ti});
        }
        targets.push_back({optimization::SupportTrajectory::positionAt(path, cycleEnd), cycleEnd});

        const Eigen::Vector2d cycleStart = position;
        const double cycleBegin = t;
        for (const Waypoint &target : targets)
        {
            const double dt = target.time - t;
            const Eigen::Vector2d step = target.position - position;
            const Eigen::Vector2d v = step / dt;
            // First instants at which the goal is reached, an obstacle is touched, the workspace is left.
            const double goalTau =
                ext::relative_motion::firstTimeWithin(position - goal, v, dt, options_.goalTolerance);
            const double contact = std::min(truth.firstContactTime(position, t, target.position, target.time),
                                            t + dt * staticObstacles.firstContactFraction(position, target.position));
            const double outside = boundary.contains(target.position)
                                       ? std::numeric_limits<double>::infinity()
                                       : t + dt * boundary.insideFraction(position, target.position);
            const double failure = std::min(contact, outside);
            double end = target.time;
            if (std::isfinite(goalTau) && t + goalTau <= failure)
            {
                end = t + goalTau;
                result.success = true;
                result.outcome = Outcome::GOAL;
                finished = true;
            }
            else if (std::isfinite(failure))
            {
                end = failure;
                result.outcome = Outcome::COLLISION;
                finished = true;
            }
            const Eigen::Vector2d endPosition = position + v * (end - t);
            result.minClearance = std::min({result.minClearance, truth.minimumClearance(position, t, endPosition, end),
                                            staticObstacles.minimumClearance(position, endPosition)});
            if (result.outcome == Outcome::COLLISION)
                result.minClearance = std::min(
                    {result.minClearance, truth.clearance(endPosition, end), staticObstacles.clearance(endPosition)});
            result.pathLength += (endPosition - position).norm();
            position = endPosition;
            velocity = v;
            t = end;
            result.executed.emplace_back(position.x(), position.y(), t);
            if (finished)
                break;
        }
        // The cycle's mean velocity, and its change since the previous cycle.
        if (t > cycleBegin)
        {
            const Eigen::Vector2d cycleVelocity = (position - cycleStart) / (t - cycleBegin);
            sumSquaredAcceleration += ((cycleVelocity - previousCycleVelocity) / options_.controlPeriod).squaredNorm();
            previousCycleVelocity = cycleVelocity;
            ++cycles;
        }
    }

    result.timeCost = result.success ? t - t0 : options_.maxTime;
    result.meanSquaredAcceleration = cycles > 0 ? sumSquaredAcceleration / cycles : 0.0;
    return result;
}
}  // namespace stplan::benchmarks
