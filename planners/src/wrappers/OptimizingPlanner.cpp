#include "stplan/planners/wrappers/OptimizingPlanner.h"

#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include "stplan/ompl_ext/StateTimeValidityChecker.h"
#include "stplan/ompl_ext/ValidatedPlanner.h"
#include "stplan/optimization/PathMetrics.h"
#include "stplan/optimization/SupportTrajectory.h"
#include "stplan/planners/PlanningQuery.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace stplan::planners
{
using optimization::TrajectoryOptimizer;
using spaces::StateTimeSpace;

namespace
{
std::string number(double value)
{
    std::ostringstream out;
    out.precision(17);
    out << value;
    return out.str();
}

/** How far the query's start may lie from the previous trajectory for a warm start, m. */
constexpr double ON_TRAJECTORY = 1e-6;

double timeOf(const ompl::geometric::PathGeometric &path, std::size_t i)
{
    return path.getState(i)->as<StateTimeSpace::StateType>()->time();
}

/** The rest of previous from start on (start, then previous's states after start's time), if start continues it:
    its time strictly inside previous and its position on previous within ON_TRAJECTORY; null otherwise. */
std::shared_ptr<ompl::geometric::PathGeometric> continuation(const ompl::geometric::PathGeometric &previous,
                                                             const ompl::base::State *start)
{
    const std::size_t n = previous.getStateCount();
    const auto *s = start->as<StateTimeSpace::StateType>();
    const double t0 = s->time();
    if (n < 2 || !(t0 > timeOf(previous, 0) + 1e-9) || !(t0 < timeOf(previous, n - 1) - 1e-9))
        return nullptr;
    if ((optimization::SupportTrajectory::positionAt(previous, t0) - s->position()).norm() > ON_TRAJECTORY)
        return nullptr;
    auto rest = std::make_shared<ompl::geometric::PathGeometric>(previous.getSpaceInformation(), start);
    for (std::size_t i = 0; i < n; ++i)
        if (timeOf(previous, i) > t0 + 1e-9)
            rest->append(previous.getState(i));
    return rest;
}
}  // namespace

OptimizingPlanner::OptimizingPlanner(const ompl::base::SpaceInformationPtr &si, ompl::base::PlannerPtr inner,
                                     const std::string &name, const TrajectoryOptimizer::Options &options)
    : ompl::base::Planner(si, name), inner_(std::move(inner)), optimizer_(options)
{
    if (!inner_)
        throw world::Exception(name + ": no inner planner");
    if (inner_->getSpaceInformation() != si)
        throw world::Exception(name + ": the inner planner must use the same SpaceInformation");
    if (!dynamic_cast<const StateTimeSpace *>(si->getStateSpace().get()))
        throw world::Exception(name + ": the state space must be a stplan::spaces::StateTimeSpace");
    // The back end falls back to the inner path when its own result is not valid, so that path must be valid.
    if (!ext::isSelfValidating(inner_))
        inner_ = std::make_shared<ext::ValidatedPlanner>(si, inner_);
    specs_ = inner_->getSpecs();
    // The inner planner's parameters under their own names, then the back end's.
    params().include(inner_->params());
    declareParam<double>("tesdf_qc", this, &OptimizingPlanner::setQc, &OptimizingPlanner::getQc, "0.001:0.001:100.");
    declareParam<double>("tesdf_epsilon", this, &OptimizingPlanner::setEpsilon, &OptimizingPlanner::getEpsilon,
                         "0.:0.01:2.");
    declareParam<double>("tesdf_sigma", this, &OptimizingPlanner::setSigma, &OptimizingPlanner::getSigma,
                         "0.001:0.001:1.");
    declareParam<double>("tesdf_time_step", this, &OptimizingPlanner::setTimeStep, &OptimizingPlanner::getTimeStep,
                         "0.01:0.01:1.");
    declareParam<int>("tesdf_iterations", this, &OptimizingPlanner::setIterations, &OptimizingPlanner::getIterations,
                      "1:1:200");
    declareParam<double>("tesdf_end_slack", this, &OptimizingPlanner::setEndSlack, &OptimizingPlanner::getEndSlack,
                         "0.:0.1:5.");
    declareParam<double>("tesdf_boundary_clearance", this, &OptimizingPlanner::setBoundaryClearance,
                         &OptimizingPlanner::getBoundaryClearance, "0.:0.1:5.");
    declareParam<double>("tesdf_boundary_sigma", this, &OptimizingPlanner::setBoundaryClearanceSigma,
                         &OptimizingPlanner::getBoundaryClearanceSigma, "0.001:0.001:1.");
    declareParam<double>("tesdf_slack_acceleration", this, &OptimizingPlanner::setSlackAcceleration,
                         &OptimizingPlanner::getSlackAcceleration, "0.1:0.1:20.");
    declareParam<std::string>("tesdf_swept", this, &OptimizingPlanner::setSweptQuery, &OptimizingPlanner::getSweptQuery,
                              "segment,synchronized");
    declareParam<std::string>("tesdf_swept_motion", this, &OptimizingPlanner::setSweptMotion,
                              &OptimizingPlanner::getSweptMotion, "velocity,chord");
    declareParam<std::string>("tesdf_field", this, &OptimizingPlanner::setField, &OptimizingPlanner::getField,
                              "analytic,grid");
    declareParam<std::string>("tesdf_solver", this, &OptimizingPlanner::setSolver, &OptimizingPlanner::getSolver,
                              "chain,ceres");
    declareParam<bool>("tesdf_warm_start", this, &OptimizingPlanner::setWarmStart, &OptimizingPlanner::getWarmStart,
                       "0,1");
}

OptimizingPlanner::OptimizingPlanner(const ompl::base::SpaceInformationPtr &si, ompl::base::PlannerPtr inner,
                                     const std::string &name)
    : OptimizingPlanner(si, std::move(inner), name, TrajectoryOptimizer::Options())
{
}

template <class Setter>
void OptimizingPlanner::updateOptions(Setter &&setter)
{
    TrajectoryOptimizer::Options options = optimizer_.options();
    setter(options);
    std::string error;
    if (!options.isValid(&error))
        throw world::Exception(getName() + ": " + error);
    optimizer_ = TrajectoryOptimizer(options);
}

template <class T>
void OptimizingPlanner::setOption(T Options::*field, T value)
{
    updateOptions([&](Options &o) { o.*field = value; });
}
template void OptimizingPlanner::setOption<double>(double Options::*field, double value);
template void OptimizingPlanner::setOption<int>(int Options::*field, int value);

void OptimizingPlanner::setOptimizerOptions(const TrajectoryOptimizer::Options &options)
{
    updateOptions([&](TrajectoryOptimizer::Options &o) { o = options; });
}

void OptimizingPlanner::setSweptQuery(const std::string &query)
{
    if (query != "segment" && query != "synchronized")
        throw world::Exception(getName() + ": tesdf_swept must be segment or synchronized, got '" + query + "'");
    updateOptions([&](TrajectoryOptimizer::Options &o) { o.sweptSegment = query == "segment"; });
}

std::string OptimizingPlanner::getSweptQuery() const
{
    return getOptimizerOptions().sweptSegment ? "segment" : "synchronized";
}

void OptimizingPlanner::setSweptMotion(const std::string &motion)
{
    if (motion != "velocity" && motion != "chord")
        throw world::Exception(getName() + ": tesdf_swept_motion must be velocity or chord, got '" + motion + "'");
    updateOptions([&](TrajectoryOptimizer::Options &o) { o.sweptChord = motion == "chord"; });
}

std::string OptimizingPlanner::getSweptMotion() const
{
    return getOptimizerOptions().sweptChord ? "chord" : "velocity";
}

void OptimizingPlanner::setField(const std::string &field)
{
    if (field != "analytic" && field != "grid")
        throw world::Exception(getName() + ": tesdf_field must be analytic or grid, got '" + field + "'");
    updateOptions(
        [&](TrajectoryOptimizer::Options &o)
        { o.field = field == "grid" ? TrajectoryOptimizer::Field::GRID : TrajectoryOptimizer::Field::ANALYTIC; });
}

std::string OptimizingPlanner::getField() const
{
    return getOptimizerOptions().field == TrajectoryOptimizer::Field::GRID ? "grid" : "analytic";
}

void OptimizingPlanner::setSolver(const std::string &solver)
{
    if (solver != "chain" && solver != "ceres")
        throw world::Exception(getName() + ": tesdf_solver must be chain or ceres, got '" + solver + "'");
    updateOptions(
        [&](TrajectoryOptimizer::Options &o)
        { o.solver = solver == "ceres" ? TrajectoryOptimizer::Solver::CERES : TrajectoryOptimizer::Solver::CHAIN; });
}

std::string OptimizingPlanner::getSolver() const
{
    return getOptimizerOptions().solver == TrajectoryOptimizer::Solver::CERES ? "ceres" : "chain";
}

void OptimizingPlanner::setWarmStart(bool warmStart)
{
    warmStart_ = warmStart;
    if (!warmStart_)
        previous_.reset();
}

void OptimizingPlanner::setProblemDefinition(const ompl::base::ProblemDefinitionPtr &pdef)
{
    ompl::base::Planner::setProblemDefinition(pdef);
    inner_->setProblemDefinition(pdef);
}

void OptimizingPlanner::setup()
{
    ompl::base::Planner::setup();
    environment_ = PlanningQuery::requireChecker(*this).getEnvironment();
    if (!inner_->isSetup())
        inner_->setup();
}

void OptimizingPlanner::clear()
{
    ompl::base::Planner::clear();
    inner_->clear();
    lastFrontEndMs_ = 0.0;
    lastBackEndMs_ = 0.0;
    lastSummary_ = TrajectoryOptimizer::Summary();
}

void OptimizingPlanner::clearQuery()
{
    ompl::base::Planner::clearQuery();
    inner_->clearQuery();
}

void OptimizingPlanner::getPlannerData(ompl::base::PlannerData &data) const
{
    inner_->getPlannerData(data);
}

ompl::base::PlannerStatus OptimizingPlanner::solve(const ompl::base::PlannerTerminationCondition &ptc)
{
    using Clock = std::chrono::steady_clock;
    checkValidity();
    if (inner_->getProblemDefinition() != pdef_)
        inner_->setProblemDefinition(pdef_);
    lastSummary_ = TrajectoryOptimizer::Summary();
    lastBackEndMs_ = 0.0;
    lastWarmStarted_ = false;
    const auto frontBegin = Clock::now();
    const ompl::base::PlannerStatus status = inner_->solve(ptc);
    lastFrontEndMs_ = std::chrono::duration<double, std::milli>(Clock::now() - frontBegin).count();
    const auto backBegin = Clock::now();
    const bool exact = status == ompl::base::PlannerStatus::EXACT_SOLUTION;
    std::shared_ptr<ompl::geometric::PathGeometric> path;
    if ((exact || status == ompl::base::PlannerStatus::APPROXIMATE_SOLUTION) && pdef_->hasSolution())
        path = std::dynamic_pointer_cast<ompl::geometric::PathGeometric>(pdef_->getSolutionPath());
    if (path && path->getStateCount() == 0)
        path.reset();
    if (pdef_->getStartStateCount() == 0)
        return status;
    const ompl::base::State *start = pdef_->getStartState(0);
    const Eigen::Vector2d startVelocity = start->as<StateTimeSpace::StateType>()->velocity();

    // The previous trajectory's rest, if this query continues it, it is still valid and it is not slower than the
    // inner planner's exact path would be once optimized.
    std::shared_ptr<ompl::geometric::PathGeometric> warm;
    if (warmStart_ && previous_)
    {
        warm = continuation(*previous_, start);
        if (warm && (!std::isinf(optimization::firstInvalidTime(*warm)) ||
                     !pdef_->getGoal()->isSatisfied(warm->getState(warm->getStateCount() - 1))))
            warm.reset();
        if (warm && exact && path->getStateCount() >= 2 &&
            timeOf(*warm, warm->getStateCount() - 1) >
                timeOf(*path, path->getStateCount() - 1) + optimizer_.endSlack(*path, startVelocity) + 1e-9)
            warm.reset();
    }
    previous_.reset();
    if (!warm && !path)
        return status;

    auto optimized = std::make_shared<ompl::geometric::PathGeometric>(si_);
    TrajectoryOptimizer::Query query;
    query.path = warm ? warm.get() : path.get();
    query.startVelocity = startVelocity;
    query.endCondition = warm || exact ? TrajectoryOptimizer::EndCondition::HOLD_EXACTLY
                                       : TrajectoryOptimizer::EndCondition::HOLD_SOFTLY;
    query.goal = pdef_->getGoal().get();
    query.warmStart = warm != nullptr;
    // The inner planner is self-validating (the constructor wraps it otherwise) and the warm input was just checked.
    query.inputKnownValid = true;
    lastSummary_ = optimizer_.optimize(query, *environment_, ptc, optimized.get());
    lastWarmStarted_ = query.warmStart;
    ++optimizedCount_;
    if (lastSummary_.fellBack)
        ++fallbackCount_;
    if (lastWarmStarted_)
        ++warmStartCount_;
    double difference = 0.0;
    const bool satisfied =
        pdef_->getGoal()->isSatisfied(optimized->getState(optimized->getStateCount() - 1), &difference);
    pdef_->clearSolutionPaths();
    pdef_->addSolutionPath(optimized, !satisfied, satisfied ? 0.0 : difference, getName());
    // Only a trajectory with the back end's velocity annotations is worth continuing: an optimized one, or the warm
    // input it fell back to.
    if (warmStart_ && satisfied && (!lastSummary_.fellBack || lastWarmStarted_))
        previous_ = std::make_shared<ompl::geometric::PathGeometric>(*optimized);
    lastBackEndMs_ = std::chrono::duration<double, std::milli>(Clock::now() - backBegin).count();
    // A partial input whose optimized path reaches the goal (it is validated) is an exact solution now; an exact one
    // keeps its end point fixed, so it stays exact.
    return satisfied ? ompl::base::PlannerStatus::EXACT_SOLUTION : ompl::base::PlannerStatus::APPROXIMATE_SOLUTION;
}

void OptimizingPlanner::addRunProperties(const ompl::base::PlannerPtr &planner,
                                         std::map<std::string, std::string> &properties)
{
    const auto *optimizing = dynamic_cast<const OptimizingPlanner *>(planner.get());
    if (optimizing == nullptr)
        return;
    const TrajectoryOptimizer::Summary &summary = optimizing->getLastSummary();
    properties["front_end_time_s REAL"] = number(optimizing->getLastFrontEndMs() / 1000.0);
    properties["back_end_time_s REAL"] = number(optimizing->getLastBackEndMs() / 1000.0);
    properties["back_end_cost REAL"] = number(summary.finalCost);
    properties["back_end_initial_cost REAL"] = number(summary.initialCost);
    properties["back_end_iterations INTEGER"] = std::to_string(summary.iterations);
    properties["back_end_fallback BOOLEAN"] = summary.fellBack ? "1" : "0";
    properties["back_end_input_valid BOOLEAN"] = summary.inputValid ? "1" : "0";
    properties["back_end_mean_sq_accel_m2_s4 REAL"] = number(summary.outputMeanSquaredAcceleration);
    properties["back_end_input_mean_sq_accel_m2_s4 REAL"] = number(summary.inputMeanSquaredAcceleration);
}
}  // namespace stplan::planners
