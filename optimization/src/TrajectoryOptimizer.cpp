#include "stplan/optimization/TrajectoryOptimizer.h"

#include <ceres/iteration_callback.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "factors/BoundaryFactor.h"
#include "factors/EndPointFactor.h"
#include "factors/GpPriorFactor.h"
#include "factors/PointObstacleFactor.h"
#include "factors/SegmentSpeedFactor.h"
#include "factors/SweptObstacleFactor.h"
#include "factors/VelocityLimitFactor.h"
#include "stplan/optimization/AnalyticTimedEsdf.h"
#include "stplan/optimization/GpPrior.h"
#include "stplan/optimization/GridTimedEsdf.h"
#include "stplan/optimization/PathMetrics.h"
#include "stplan/optimization/SupportTrajectory.h"
#include "stplan/spaces/Exception.h"
#include "stplan/spaces/StateTimeSpace.h"

namespace stplan::optimization
{
namespace
{
using Clock = std::chrono::steady_clock;
using Summary = TrajectoryOptimizer::Summary;

/** How far beyond the initial guess's bounding box the GRID field reaches, m. */
constexpr double GRID_PADDING = 2.0;

double msSince(Clock::time_point begin)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - begin).count();
}

/** Stops the solve when the planner's termination condition fires; Ceres then keeps the last accepted iterate. */
class TerminationCallback final : public ceres::IterationCallback
{
public:
    explicit TerminationCallback(const ompl::base::PlannerTerminationCondition &ptc) : ptc_(ptc) {}
    ceres::CallbackReturnType operator()(const ceres::IterationSummary & /*summary*/) override
    {
        return ptc_() ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
    }

private:
    const ompl::base::PlannerTerminationCondition &ptc_;
};

/** Appends "name = value violated: constraint" to error and returns false, in the manner of Ceres's OPTION_*. */
bool violated(std::string *error, const char *name, double value, const char *constraint)
{
    if (error != nullptr)
    {
        char buffer[256];
        std::snprintf(buffer, sizeof(buffer),
                      "Invalid configuration. TrajectoryOptimizer::Options::%s = %g. Violated constraint: %s", name,
                      value, constraint);
        *error = buffer;
    }
    return false;
}

/** The extra support steps after the input's end (Options::endTimeSlack): the time a trajectory loses against the
    input by keeping its speed margin, plus by changing from the robot's velocity to the input's first one at
    slackAcceleration (a deficit of dv^2 / (2 a) metres, recovered at vMax), capped. */
int slackSteps(const TrajectoryOptimizer::Options &options, const ompl::geometric::PathGeometric &input,
               const Eigen::Vector2d &startVelocity, double vMax)
{
    const auto *first = input.getState(0)->as<spaces::StateTimeSpace::StateType>();
    const auto *second = input.getState(1)->as<spaces::StateTimeSpace::StateType>();
    const auto *last = input.getState(input.getStateCount() - 1)->as<spaces::StateTimeSpace::StateType>();
    const double duration = last->time() - first->time();
    const double firstStep = second->time() - first->time();
    const Eigen::Vector2d inputVelocity = firstStep > 0.0
                                              ? Eigen::Vector2d((second->position() - first->position()) / firstStep)
                                              : Eigen::Vector2d::Zero();
    const double change = (inputVelocity - startVelocity).cwiseAbs().maxCoeff();
    const double needed = options.velocityMargin / (1.0 - options.velocityMargin) * duration +
                          change * change / (2.0 * options.slackAcceleration * vMax);
    const double slack = std::min({options.endTimeSlack, options.endTimeSlackFraction * duration, needed});
    return slack > 0.0 ? static_cast<int>(std::ceil(slack / options.timeStep - 1e-9)) : 0;
}

ceres::SparseLinearAlgebraLibraryType sparseLibrary(TrajectoryOptimizer::LinearSolver solver)
{
    switch (solver)
    {
        case TrajectoryOptimizer::LinearSolver::SUITE_SPARSE:
            return ceres::SUITE_SPARSE;
        case TrajectoryOptimizer::LinearSolver::CX_SPARSE:
            return ceres::CX_SPARSE;
        case TrajectoryOptimizer::LinearSolver::EIGEN_SPARSE:
            break;
    }
    return ceres::EIGEN_SPARSE;
}

/** Keeps the states of path up to the first one (after the start) that satisfies goal. */
void truncateAtGoal(const ompl::base::Goal &goal, ompl::geometric::PathGeometric *path)
{
    for (std::size_t k = 1; k + 1 < path->getStateCount(); ++k)
    {
        if (goal.isSatisfied(path->getState(k)))
        {
            ompl::geometric::PathGeometric head(path->getSpaceInformation());
            for (std::size_t i = 0; i <= k; ++i)
                head.append(path->getState(i));
            *path = head;
            return;
        }
    }
}

/** Returns the input unchanged, with its validity and smoothness filled in. */
void returnInput(const ompl::geometric::PathGeometric &input, const Eigen::Vector2d &startVelocity, double timeStep,
                 Summary *summary, ompl::geometric::PathGeometric *output)
{
    *output = input;
    summary->inputValid = std::isinf(firstInvalidTime(input));
    summary->inputMeanSquaredAcceleration = meanSquaredAcceleration(input, startVelocity, timeStep);
    summary->outputMeanSquaredAcceleration = summary->inputMeanSquaredAcceleration;
}

/** The problem and the solve, for any field. */
Summary run(const TrajectoryOptimizer::Options &options, const TrajectoryOptimizer::Query &query,
            SupportTrajectory support, const TimedEsdf &field, const ext::WorkspaceBoundary &boundary,
            const ompl::base::PlannerTerminationCondition &ptc, ompl::geometric::PathGeometric *output,
            Clock::time_point begin)
{
    const ompl::geometric::PathGeometric &input = *query.path;
    const Eigen::Vector2d &startVelocity = query.startVelocity;
    Summary summary;
    const auto &si = input.getSpaceInformation();
    const auto *space = si->getStateSpace()->as<spaces::StateTimeSpace>();
    const std::size_t n = support.size();
    summary.supportStates = n;
    const double limit = space->getVMax() * (1.0 - options.velocityMargin);
    const bool holdExactly = query.endCondition == TrajectoryOptimizer::EndCondition::HOLD_EXACTLY;
    const std::vector<double> &times = support.times();
    std::vector<Eigen::Vector2d> &p = support.positions();
    std::vector<Eigen::Vector2d> &v = support.velocities();
    v[0] = startVelocity;
    const Eigen::Vector2d endTarget = p[n - 1];

    ceres::Problem problem;
    for (std::size_t i = 0; i < n; ++i)
    {
        problem.AddParameterBlock(p[i].data(), 2);
        problem.AddParameterBlock(v[i].data(), 2);
    }
    problem.SetParameterBlockConstant(p[0].data());
    problem.SetParameterBlockConstant(v[0].data());
    if (holdExactly)
        problem.SetParameterBlockConstant(p[n - 1].data());
    if (options.boundVelocities)
    {
        // The per-axis speed limit is a box: hard bounds on every free velocity (the initial guess clamped into it).
        for (std::size_t i = 1; i < n; ++i)
            for (int k = 0; k < 2; ++k)
            {
                v[i][k] = std::clamp(v[i][k], -limit, limit);
                problem.SetParameterLowerBound(v[i].data(), k, -limit);
                problem.SetParameterUpperBound(v[i].data(), k, limit);
            }
    }
    const GpPrior prior(options.qc);
    const auto positionFree = [&](std::size_t i) { return i > 0 && !(holdExactly && i == n - 1); };
    for (std::size_t i = 1; i < n; ++i)
    {
        const double dt = times[i] - times[i - 1];
        problem.AddResidualBlock(GpPriorFactor::create(prior, dt), nullptr, p[i - 1].data(), v[i - 1].data(),
                                 p[i].data(), v[i].data());
        if (!options.boundVelocities)
            problem.AddResidualBlock(VelocityLimitFactor::create(limit, options.sigmaVelocity), nullptr, v[i].data());
        if (positionFree(i - 1) || positionFree(i))
            problem.AddResidualBlock(SegmentSpeedFactor::create(dt, limit, options.sigmaVelocity), nullptr,
                                     p[i - 1].data(), p[i].data());
        if (!positionFree(i))
            continue;
        problem.AddResidualBlock(BoundaryFactor::create(boundary, options.boundaryEpsilon, options.sigmaBoundary),
                                 nullptr, p[i].data());
        if (options.pointFactors)
            problem.AddResidualBlock(
                PointObstacleFactor::create(&field, times[i], options.epsilon, options.sigmaObstacle), nullptr,
                p[i].data());
        if (options.sweptFactors && i + 1 < n)
            problem.AddResidualBlock(SweptObstacleFactor::create(&field, times[i], times[i + 1] - times[i],
                                                                 options.epsilon, options.sigmaObstacle),
                                     nullptr, p[i].data(), v[i].data());
    }
    if (!holdExactly)
        problem.AddResidualBlock(EndPointFactor::create(endTarget, options.sigmaEnd), nullptr, p[n - 1].data());
    summary.residualBlocks = static_cast<std::size_t>(problem.NumResidualBlocks());

    ceres::Solver::Options solverOptions;
    solverOptions.minimizer_type = ceres::TRUST_REGION;
    solverOptions.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    solverOptions.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    solverOptions.sparse_linear_algebra_library_type = sparseLibrary(options.linearSolver);
    solverOptions.max_num_iterations = options.maxIterations;
    solverOptions.function_tolerance = options.functionTolerance;
    solverOptions.num_threads = 1;
    solverOptions.logging_type = ceres::SILENT;
    solverOptions.minimizer_progress_to_stdout = false;
    TerminationCallback callback(ptc);
    solverOptions.callbacks.push_back(&callback);
    std::string optionsError;
    if (!solverOptions.IsValid(&optionsError))
    {
        summary.termination = Summary::Termination::FAILURE;
        summary.message = optionsError;
        returnInput(input, startVelocity, options.timeStep, &summary, output);
        summary.totalMs = msSince(begin);
        return summary;
    }
    summary.buildMs = msSince(begin);

    const auto solveBegin = Clock::now();
    ceres::Solver::Summary ceresSummary;
    ceres::Solve(solverOptions, &problem, &ceresSummary);
    summary.solveMs = msSince(solveBegin);
    summary.iterations = ceresSummary.num_successful_steps + ceresSummary.num_unsuccessful_steps;
    summary.initialCost = ceresSummary.initial_cost;
    summary.finalCost = ceresSummary.final_cost;
    switch (ceresSummary.termination_type)
    {
        case ceres::CONVERGENCE:
            summary.termination = Summary::Termination::CONVERGED;
            break;
        case ceres::NO_CONVERGENCE:
            summary.termination = Summary::Termination::NO_CONVERGENCE;
            break;
        case ceres::USER_SUCCESS:
            summary.termination = Summary::Termination::STOPPED;
            break;
        default:
            summary.termination = Summary::Termination::FAILURE;
            break;
    }
    summary.message = ceresSummary.message;

    const auto validateBegin = Clock::now();
    const double inputEnd = input.getState(input.getStateCount() - 1)->as<spaces::StateTimeSpace::StateType>()->time();
    const double inputInvalid = firstInvalidTime(input);
    summary.inputValid = std::isinf(inputInvalid);
    summary.inputMeanSquaredAcceleration = meanSquaredAcceleration(input, startVelocity, options.timeStep);
    if (summary.termination == Summary::Termination::FAILURE)
    {
        *output = input;
        summary.fellBack = true;
    }
    else
    {
        *output = support.toPath(si);
        if (query.goal != nullptr)
            truncateAtGoal(*query.goal, output);
        const double optimizedInvalid = firstInvalidTime(*output);
        summary.optimizedValid = std::isinf(optimizedInvalid);
        if (optimizedInvalid < inputInvalid)
        {
            *output = input;
            summary.fellBack = true;
        }
    }
    summary.outputMeanSquaredAcceleration = meanSquaredAcceleration(*output, startVelocity, options.timeStep, inputEnd);
    summary.validateMs = msSince(validateBegin);
    summary.totalMs = msSince(begin);
    return summary;
}
}  // namespace

bool TrajectoryOptimizer::Options::isValid(std::string *error) const
{
    if (!(timeStep >= 0.01 && timeStep <= 1.0))
        return violated(error, "timeStep", timeStep, "in [0.01, 1]");
    if (!(qc > 0.0) || !std::isfinite(qc))
        return violated(error, "qc", qc, "> 0");
    if (!(epsilon >= 0.0) || !std::isfinite(epsilon))
        return violated(error, "epsilon", epsilon, ">= 0");
    if (!(sigmaObstacle > 0.0) || !std::isfinite(sigmaObstacle))
        return violated(error, "sigmaObstacle", sigmaObstacle, "> 0");
    if (!(boundaryEpsilon >= 0.0) || !std::isfinite(boundaryEpsilon))
        return violated(error, "boundaryEpsilon", boundaryEpsilon, ">= 0");
    if (!(sigmaBoundary > 0.0) || !std::isfinite(sigmaBoundary))
        return violated(error, "sigmaBoundary", sigmaBoundary, "> 0");
    if (!(velocityMargin >= 0.0 && velocityMargin < 0.5))
        return violated(error, "velocityMargin", velocityMargin, "in [0, 0.5)");
    if (!(sigmaVelocity > 0.0) || !std::isfinite(sigmaVelocity))
        return violated(error, "sigmaVelocity", sigmaVelocity, "> 0");
    if (!(sigmaEnd > 0.0) || !std::isfinite(sigmaEnd))
        return violated(error, "sigmaEnd", sigmaEnd, "> 0");
    if (!(endTimeSlack >= 0.0) || !std::isfinite(endTimeSlack))
        return violated(error, "endTimeSlack", endTimeSlack, ">= 0");
    if (!(endTimeSlackFraction >= 0.0 && endTimeSlackFraction <= 1.0))
        return violated(error, "endTimeSlackFraction", endTimeSlackFraction, "in [0, 1]");
    if (!(slackAcceleration > 0.0) || !std::isfinite(slackAcceleration))
        return violated(error, "slackAcceleration", slackAcceleration, "> 0");
    if (!(gridResolution > 0.0) || !std::isfinite(gridResolution))
        return violated(error, "gridResolution", gridResolution, "> 0");
    if (maxIterations < 1)
        return violated(error, "maxIterations", maxIterations, ">= 1");
    if (!(functionTolerance > 0.0) || !std::isfinite(functionTolerance))
        return violated(error, "functionTolerance", functionTolerance, "> 0");
    return true;
}

std::string TrajectoryOptimizer::Summary::briefReport() const
{
    char buffer[384];
    std::snprintf(buffer, sizeof(buffer),
                  "TESDF: %s after %d iterations, cost %.4g -> %.4g, %zu states, %zu residual blocks, %.3f ms (build "
                  "%.3f, solve %.3f, validate %.3f); input %s, optimized %s%s; mean sq. accel. %.4g -> %.4g m^2/s^4",
                  terminationName(termination), iterations, initialCost, finalCost, supportStates, residualBlocks,
                  totalMs, buildMs, solveMs, validateMs, inputValid ? "valid" : "invalid",
                  optimizedValid ? "valid" : "invalid", fellBack ? ", fell back to the input" : "",
                  inputMeanSquaredAcceleration, outputMeanSquaredAcceleration);
    return buffer;
}

const char *TrajectoryOptimizer::terminationName(Summary::Termination termination)
{
    switch (termination)
    {
        case Summary::Termination::CONVERGED:
            return "converged";
        case Summary::Termination::NO_CONVERGENCE:
            return "no_convergence";
        case Summary::Termination::STOPPED:
            return "stopped";
        case Summary::Termination::FAILURE:
            return "failure";
        case Summary::Termination::SKIPPED:
            break;
    }
    return "skipped";
}

TrajectoryOptimizer::TrajectoryOptimizer(const Options &options) : options_(options)
{
    std::string error;
    if (!options_.isValid(&error))
        throw Exception(error);
}

TrajectoryOptimizer::TrajectoryOptimizer() : TrajectoryOptimizer(Options()) {}

namespace
{
/** Resamples the query's path into *support, or fills summary and *output and returns false when there is nothing
    to optimize. */
bool prepare(const TrajectoryOptimizer::Options &options, const TrajectoryOptimizer::Query &query,
             const ompl::base::PlannerTerminationCondition &ptc, SupportTrajectory *support, Summary *summary,
             ompl::geometric::PathGeometric *output, Clock::time_point begin)
{
    const ompl::geometric::PathGeometric &input = *query.path;
    const auto *space =
        dynamic_cast<const spaces::StateTimeSpace *>(input.getSpaceInformation()->getStateSpace().get());
    if (space == nullptr)
    {
        summary->termination = Summary::Termination::FAILURE;
        summary->message = "the path's state space is not a stplan::spaces::StateTimeSpace";
        *output = input;
        summary->totalMs = msSince(begin);
        return false;
    }
    if (input.getStateCount() >= 2 && !ptc())
    {
        *support = SupportTrajectory::fromPath(input, options.timeStep,
                                               slackSteps(options, input, query.startVelocity, space->getVMax()));
        if (support->size() >= 2)
            return true;
        summary->message = "the path does not move forward in time";
    }
    else
        summary->message = input.getStateCount() < 2 ? "a path of fewer than two states" : "no time left";
    returnInput(input, query.startVelocity, options.timeStep, summary, output);
    summary->totalMs = msSince(begin);
    return false;
}

/** The summary of a call that failed with an exception (which must not leave optimize()). */
Summary failure(const TrajectoryOptimizer::Query &query, const char *what, ompl::geometric::PathGeometric *output,
                Clock::time_point begin)
{
    Summary summary;
    summary.termination = Summary::Termination::FAILURE;
    summary.message = what;
    *output = *query.path;
    summary.fellBack = true;
    summary.totalMs = msSince(begin);
    return summary;
}
}  // namespace

Summary TrajectoryOptimizer::optimize(const Query &query, const ext::DynamicEnvironment &environment,
                                      const ompl::base::PlannerTerminationCondition &ptc,
                                      ompl::geometric::PathGeometric *output) const
{
    const auto begin = Clock::now();
    try
    {
        Summary summary;
        SupportTrajectory support;
        if (!prepare(options_, query, ptc, &support, &summary, output, begin))
            return summary;
        const std::vector<double> &times = support.times();
        if (options_.field == Field::GRID)
        {
            GridTimedEsdf::Options gridOptions;
            gridOptions.resolution = options_.gridResolution;
            // The grid covers the initial guess with room to move (GRID_PADDING), within the workspace's box.
            Eigen::Vector2d lower = support.positions().front();
            Eigen::Vector2d upper = lower;
            for (const Eigen::Vector2d &p : support.positions())
            {
                lower = lower.cwiseMin(p);
                upper = upper.cwiseMax(p);
            }
            const Eigen::Vector2d padding = Eigen::Vector2d::Constant(GRID_PADDING + options_.epsilon);
            lower = (lower - padding).cwiseMax(environment.boundary().lowerCorner());
            upper = (upper + padding).cwiseMin(environment.boundary().upperCorner());
            const GridTimedEsdf field(lower, upper, environment.obstacles(), environment.staticObstacles(), times,
                                      gridOptions);
            return run(options_, query, std::move(support), field, environment.boundary(), ptc, output, begin);
        }
        AnalyticTimedEsdf::Options fieldOptions;
        fieldOptions.sweptQuery = options_.sweptSegment ? AnalyticTimedEsdf::SweptQuery::SEGMENT
                                                        : AnalyticTimedEsdf::SweptQuery::SYNCHRONIZED;
        AnalyticTimedEsdf field(environment.obstacles(), environment.staticObstacles(), fieldOptions);
        std::vector<double> durations(times.size(), 0.0);
        for (std::size_t i = 0; i + 1 < times.size(); ++i)
            durations[i] = times[i + 1] - times[i];
        field.setSlices(times, durations);
        return run(options_, query, std::move(support), field, environment.boundary(), ptc, output, begin);
    }
    catch (const std::exception &e)
    {
        return failure(query, e.what(), output, begin);
    }
}

Summary TrajectoryOptimizer::optimize(const Query &query, const TimedEsdf &field,
                                      const ext::WorkspaceBoundary &boundary,
                                      const ompl::base::PlannerTerminationCondition &ptc,
                                      ompl::geometric::PathGeometric *output) const
{
    const auto begin = Clock::now();
    try
    {
        Summary summary;
        SupportTrajectory support;
        if (!prepare(options_, query, ptc, &support, &summary, output, begin))
            return summary;
        return run(options_, query, std::move(support), field, boundary, ptc, output, begin);
    }
    catch (const std::exception &e)
    {
        return failure(query, e.what(), output, begin);
    }
}
}  // namespace stplan::optimization
