#include "stplan/benchmarks/ClosedLoopRunner.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "ConfiguredPlanner.h"
#include "stplan/benchmarks/EvalOptionTable.h"
#include "stplan/benchmarks/FeasibilityCeiling.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/optimization/SupportTrajectory.h"
#include "stplan/planners/wrappers/OptimizingPlanner.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/ConstantVelocityPredictor.h"
#include "stplan/world/Exception.h"
#include "stplan/world/RelativeMotion.h"

namespace stplan::benchmarks
{
namespace
{
using ompl::geometric::PathGeometric;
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

/** A waypoint of the executed motion. */
struct Waypoint
{
    Eigen::Vector2d position;
    double time;
};

/** One planning call: its wall-clock time and the path it returned (null when it found none). */
struct PlanningCall
{
    double ms;
    ompl::base::PathPtr path;
};

/** One trial's closed loop (docs/DESIGN.md Section 7): the robot's state, the plan it executes, and what the trial has
    measured so far (written into the result). Each cycle observes, plans under the time limit, applies the deadline
    rule and executes one control period; ended() says when the trial is over. */
class TrialLoop
{
public:
    TrialLoop(const EvalOptions &options, const world::World &world, const scenarios::Scenario &scenario,
              ext::StateTimeSetup &setup, ompl::base::PlannerPtr planner, TrialResult &result)
        : options_(options),
          world_(world),
          setup_(setup),
          planner_(std::move(planner)),
          optimizing_(dynamic_cast<const planners::OptimizingPlanner *>(planner_.get())),
          goal_(scenario.goal),
          t0_(result.startTime),
          deadline_(result.startTime + options.maxTime),
          position_(scenario.start),
          t_(result.startTime),
          result_(result)
    {
        result_.minClearance = std::numeric_limits<double>::infinity();
        result_.executed.emplace_back(position_.x(), position_.y(), t_);
    }

    /** \brief At the start of a cycle: true once the trial is over, with its outcome set (the goal reached, a
        collision, or the time up). */
    bool ended()
    {
        if (finished_)
            return true;
        if ((position_ - goal_).norm() <= options_.goalTolerance)
        {
            result_.success = true;
            result_.outcome = Outcome::GOAL;
            return true;
        }
        if (t_ >= deadline_ - 1e-9)
        {
            result_.outcome = Outcome::TIMEOUT;
            return true;
        }
        return false;
    }

    /** \brief Observe and predict: gives the planner the obstacles as observed now and predicted at constant
        velocity (or their true future, with the oracle option), widened by the safety margin, and the query from
        the robot's current state. */
    void observe()
    {
        world::MovingObstacles believed = options_.oracle
                                              ? world_.groundTruthWindow(t_, deadline_ + options_.horizon)
                                              : predictor_.predict(world_.observe(t_, options_.controlPeriod));
        if (options_.safetyMargin > 0.0)
            addSafetyMargin(believed);
        setup_.setObstacles(std::move(believed));
        setup_.setQuery(position_, velocity_, t_, goal_);
    }

    /** \brief One planning call under the wall-clock budget; records its times. */
    PlanningCall plan()
    {
        const auto begin = std::chrono::steady_clock::now();
        planner_->clear();
        planner_->setProblemDefinition(setup_.getProblemDefinition());
        const ompl::base::PlannerStatus status =
            planner_->solve(ompl::base::timedPlannerTerminationCondition(options_.timeLimit));
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
        result_.planMs.push_back(ms);
        // An X+TESDF planner reports its own split; any other planner is all front end.
        result_.frontMs.push_back(optimizing_ != nullptr ? optimizing_->getLastFrontEndMs() : ms);
        result_.backMs.push_back(optimizing_ != nullptr ? optimizing_->getLastBackEndMs() : 0.0);

        const auto pdef = setup_.getProblemDefinition();
        const bool hasPath = (status == ompl::base::PlannerStatus::EXACT_SOLUTION ||
                              status == ompl::base::PlannerStatus::APPROXIMATE_SOLUTION) &&
                             pdef->hasSolution();
        if (recorded())
        {
            PlannedPath planned;
            planned.time = t_;
            if (hasPath)
                for (const auto *state : pdef->getSolutionPath()->as<PathGeometric>()->getStates())
                {
                    const auto *s = state->as<spaces::StateTimeSpace::StateType>();
                    planned.waypoints.emplace_back(s->position().x(), s->position().y(), s->time());
                }
            result_.plans.push_back(std::move(planned));
        }
        return {ms, hasPath ? pdef->getSolutionPath() : nullptr};
    }

    /** \brief The deadline rule: with the realtime option, a plan that came later than the control period is not
        used; the robot goes on executing the plan it has (holding its position once that plan ends). Otherwise the
        new plan is taken. Returns false, with the outcome set, when the robot has no plan to execute. */
    bool applyDeadlineRule(const PlanningCall &call)
    {
        const bool late = options_.realtime && call.ms > 1e3 * options_.controlPeriod && currentPlan_ != nullptr;
        if (late)
            ++result_.deadlineMisses;
        else if (call.path)
        {
            currentPlan_ = std::make_unique<PathGeometric>(*call.path->as<PathGeometric>());
            if (!result_.plans.empty() && recorded())
                result_.plans.back().used = true;
        }
        else
        {
            result_.outcome = Outcome::PLANNER_FAILURE;
            return false;
        }
        return true;
    }

    /** \brief Executes one control period of the current plan, segment by segment, scoring each against the
        ground truth; the trial ends inside it at the goal, at a contact or on leaving the workspace. */
    void executeControlPeriod()
    {
        const Eigen::Vector2d cycleStart = position_;
        const double cycleBegin = t_;
        for (const Waypoint &target : cycleTargets())
        {
            const double dt = target.time - t_;
            const Eigen::Vector2d step = target.position - position_;
            const Eigen::Vector2d v = step / dt;
            advance(v, segmentEnd(target, v, dt));
            if (finished_)
                break;
        }
        recordCycleAcceleration(cycleStart, cycleBegin);
        if (options_.plannedVelocity && !finished_)
            handOffPlannedVelocity();
    }

    /** \brief The trial's time cost (the maximum time for a failure) and mean squared acceleration. */
    void score()
    {
        result_.timeCost = result_.success ? t_ - t0_ : options_.maxTime;
        result_.meanSquaredAcceleration = cycles_ > 0 ? sumSquaredAcceleration_ / cycles_ : 0.0;
    }

private:
    /** The trial's plans are recorded (EvalOptions::recordedTrials). */
    bool recorded() const { return static_cast<double>(result_.trial) < options_.recordedTrials; }

    /** The margin never puts the robot inside a disc it is outside of now: near obstacles get less. */
    void addSafetyMargin(world::MovingObstacles &believed) const
    {
        for (auto &track : believed.tracks())
        {
            Eigen::Vector2d now;
            const double slack =
                track.positionAt(t_, &now) ? (position_ - now).norm() - track.radius() - 1e-6 : options_.safetyMargin;
            const double margin = std::clamp(slack, 0.0, options_.safetyMargin);
            if (margin > 0.0)
                track.setRadius(track.radius() + margin);
        }
    }

    /** The breakpoints of the next control period: the plan's waypoints inside it and its end. */
    std::vector<Waypoint> cycleTargets() const
    {
        const PathGeometric &path = *currentPlan_;
        const double cycleEnd = std::min(t_ + options_.controlPeriod, deadline_);
        std::vector<Waypoint> targets;
        for (std::size_t i = 0; i < path.getStateCount(); ++i)
        {
            const double ti = path.getState(i)->as<StateTimeSpace::StateType>()->time();
            if (ti > t_ + 1e-12 && ti < cycleEnd - 1e-12)
                targets.push_back({optimization::SupportTrajectory::positionAt(path, ti), ti});
        }
        targets.push_back({optimization::SupportTrajectory::positionAt(path, cycleEnd), cycleEnd});
        return targets;
    }

    /** Where the straight motion at velocity v towards target, dt from now, stops: the first instant at which the goal
       is reached, an obstacle is touched or the workspace is left (which ends the trial, with its outcome), else the
        target's time. */
    double segmentEnd(const Waypoint &target, const Eigen::Vector2d &v, double dt)
    {
        const auto &truth = world_.groundTruth();
        const auto &staticObstacles = world_.staticObstacles();
        const auto &boundary = world_.boundary();
        const double goalTau =
            world::relative_motion::firstTimeWithin(position_ - goal_, v, dt, options_.goalTolerance);
        const double contact = std::min(truth.firstContactTime(position_, t_, target.position, target.time),
                                        t_ + dt * staticObstacles.firstContactFraction(position_, target.position));
        const double outside = boundary.contains(target.position)
                                   ? std::numeric_limits<double>::infinity()
                                   : t_ + dt * boundary.insideFraction(position_, target.position);
        const double failure = std::min(contact, outside);
        if (std::isfinite(goalTau) && t_ + goalTau <= failure)
        {
            result_.success = true;
            result_.outcome = Outcome::GOAL;
            finished_ = true;
            return t_ + goalTau;
        }
        if (std::isfinite(failure))
        {
            result_.outcome = Outcome::COLLISION;
            finished_ = true;
            return failure;
        }
        return target.time;
    }

    /** Moves the robot at velocity v until `end`, scoring the motion against the ground truth. */
    void advance(const Eigen::Vector2d &v, double end)
    {
        const auto &truth = world_.groundTruth();
        const auto &staticObstacles = world_.staticObstacles();
        const Eigen::Vector2d endPosition = position_ + v * (end - t_);
        result_.minClearance = std::min({result_.minClearance, truth.minimumClearance(position_, t_, endPosition, end),
                                         staticObstacles.minimumClearance(position_, endPosition)});
        if (result_.outcome == Outcome::COLLISION)
            result_.minClearance = std::min(
                {result_.minClearance, truth.clearance(endPosition, end), staticObstacles.clearance(endPosition)});
        result_.pathLength += (endPosition - position_).norm();
        position_ = endPosition;
        velocity_ = v;
        t_ = end;
        result_.executed.emplace_back(position_.x(), position_.y(), t_);
    }

    /** The planned_velocity option: when the period ended on one of the plan's states, the next call starts from
        that state's velocity (advance() left the executed piece's). */
    void handOffPlannedVelocity()
    {
        const PathGeometric &path = *currentPlan_;
        for (std::size_t i = 0; i < path.getStateCount(); ++i)
        {
            const auto *state = path.getState(i)->as<StateTimeSpace::StateType>();
            if (std::abs(state->time() - t_) <= 1e-9 * std::max(1.0, std::abs(t_)))
            {
                velocity_ = state->velocity();
                return;
            }
        }
    }

    /** The cycle's mean velocity, and its change since the previous cycle. */
    void recordCycleAcceleration(const Eigen::Vector2d &cycleStart, double cycleBegin)
    {
        if (t_ <= cycleBegin)
            return;
        const Eigen::Vector2d cycleVelocity = (position_ - cycleStart) / (t_ - cycleBegin);
        sumSquaredAcceleration_ += ((cycleVelocity - previousCycleVelocity_) / options_.controlPeriod).squaredNorm();
        previousCycleVelocity_ = cycleVelocity;
        ++cycles_;
    }

    const EvalOptions &options_;
    const world::World &world_;
    ext::StateTimeSetup &setup_;
    const ompl::base::PlannerPtr planner_;
    const planners::OptimizingPlanner *const optimizing_;
    const world::ConstantVelocityPredictor predictor_{};
    const Eigen::Vector2d goal_;
    const double t0_;
    const double deadline_;

    Eigen::Vector2d position_;
    Eigen::Vector2d velocity_{Eigen::Vector2d::Zero()};
    double t_;
    std::unique_ptr<PathGeometric> currentPlan_;
    bool finished_{false};
    double sumSquaredAcceleration_{0.0};
    Eigen::Vector2d previousCycleVelocity_{Eigen::Vector2d::Zero()};  // the robot starts at rest
    int cycles_{0};
    TrialResult &result_;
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
    EvalOptionTable::check(options_);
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

double ClosedLoopRunner::drawStartTime(std::uint64_t trialSeed, const world::World &world) const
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
    throw world::InputError("scenario " + scenario_.name +
                            ": no trial start time found with the start clear of every obstacle");
}

ompl::base::PlannerPtr ClosedLoopRunner::makePlanner(const std::string &plannerName,
                                                     const ompl::base::SpaceInformationPtr &si) const
{
    return detail::createConfiguredPlanner(registry_, plannerName, si, options_.plannerParameters,
                                           detail::UndeclaredParameter::REJECT);
}

const world::World &ClosedLoopRunner::worldOf(std::uint64_t trialSeed, std::optional<world::World> *drawn) const
{
    if (!scenario_.trialWorld)
        return scenario_.world;
    *drawn = scenario_.trialWorld(trialSeed);
    return **drawn;
}

bool ClosedLoopRunner::isFeasible(int trial, std::uint64_t seed) const
{
    const std::uint64_t trialSeed = ClosedLoopRunner::trialSeed(seed, trial);
    std::optional<world::World> drawnWorld;
    const world::World &world = worldOf(trialSeed, &drawnWorld);
    return FeasibilityCeiling(scenario_, options_).search(world, drawStartTime(trialSeed, world)).feasible;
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
    std::optional<world::World> drawnWorld;
    const world::World &world = worldOf(result.seed, &drawnWorld);
    result.startTime = drawStartTime(result.seed, world);

    ext::StateTimeSetup::Options setupOptions;
    setupOptions.goalTolerance = options_.goalTolerance;
    setupOptions.horizon = options_.horizon;
    ext::StateTimeSetup setup(world.boundary(), scenario_.limits, setupOptions);
    ompl::base::PlannerPtr planner = makePlanner(plannerName, setup.getSpaceInformation());
    setup.setPlanner(planner);
    // Static polygons are part of the map: the planner knows them as they are, and they are scored too.
    setup.getEnvironment()->setStaticObstacles(world.staticObstacles());

    TrialLoop loop(options_, world, scenario_, setup, std::move(planner), result);
    while (!loop.ended())
    {
        loop.observe();
        if (!loop.applyDeadlineRule(loop.plan()))
            break;
        loop.executeControlPeriod();
    }
    loop.score();
    return result;
}
}  // namespace stplan::benchmarks
