#include "stplan/optimization/TrajectoryOptimizer.h"

#include <ceres/iteration_callback.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ChainLevenbergMarquardt.h"
#include "factors/BoundaryFactor.h"
#include "factors/ChordObstacleFactor.h"
#include "factors/EndPointFactor.h"
#include "factors/GpPriorFactor.h"
#include "factors/PointObstacleFactor.h"
#include "factors/SegmentSpeedFactor.h"
#include "factors/StackedFactor.h"
#include "factors/SweptObstacleFactor.h"
#include "factors/VelocityLimitFactor.h"
#include "stplan/optimization/AnalyticTimedEsdf.h"
#include "stplan/optimization/GpPrior.h"
#include "stplan/optimization/GridTimedEsdf.h"
#include "stplan/optimization/PathMetrics.h"
#include "stplan/optimization/SupportTrajectory.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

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

/** Resamples the query's path into *support, or fills summary and *output and returns false when there is nothing
    to optimize. */
bool resampleSupportStates(const TrajectoryOptimizer::Options &options, const TrajectoryOptimizer::Query &query,
                           const ompl::base::PlannerTerminationCondition &ptc, SupportTrajectory *support,
                           Summary *summary, ompl::geometric::PathGeometric *output, Clock::time_point begin)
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
        const int slack = query.warmStart ? 0 : slackSteps(options, input, query.startVelocity, space->getVMax());
        *support = SupportTrajectory::fromPath(input, options.timeStep, slack);
        if (query.warmStart)
            for (std::size_t i = 1; i < support->size(); ++i)
                support->velocities()[i] = SupportTrajectory::annotatedVelocityAt(input, support->times()[i]);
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

/** The summary of a call that failed with an exception (which must not leave optimize()), logged as an OMPL
    warning. */
Summary failure(const TrajectoryOptimizer::Query &query, const char *what, ompl::geometric::PathGeometric *output,
                Clock::time_point begin)
{
    OMPL_WARN("TESDF: %s; the front end's path is returned", what);
    Summary summary;
    summary.termination = Summary::Termination::FAILURE;
    summary.message = what;
    *output = *query.path;
    summary.fellBack = true;
    summary.totalMs = msSince(begin);
    return summary;
}

/** Resamples the query's support states and hands them to optimizeResampled(support, begin), which returns the
    summary; a path with nothing to optimize, or an exception, ends the call with the input. */
template <typename OptimizeResampled>
Summary withSupportStates(const TrajectoryOptimizer::Options &options, const TrajectoryOptimizer::Query &query,
                          const ompl::base::PlannerTerminationCondition &ptc, ompl::geometric::PathGeometric *output,
                          const OptimizeResampled &optimizeResampled)
{
    const auto begin = Clock::now();
    try
    {
        Summary summary;
        SupportTrajectory support;
        if (!resampleSupportStates(options, query, ptc, &support, &summary, output, begin))
            return summary;
        return optimizeResampled(std::move(support), begin);
    }
    catch (const std::exception &e)
    {
        return failure(query, e.what(), output, begin);
    }
}

/** The support states' bounding box with room to move (GRID_PADDING plus eps): where the optimizer's queries can
    need an obstacle. */
std::pair<Eigen::Vector2d, Eigen::Vector2d> fieldRegion(const TrajectoryOptimizer::Options &options,
                                                        const SupportTrajectory &support)
{
    Eigen::Vector2d lower = support.positions().front();
    Eigen::Vector2d upper = lower;
    for (const Eigen::Vector2d &p : support.positions())
    {
        lower = lower.cwiseMin(p);
        upper = upper.cwiseMax(p);
    }
    const Eigen::Vector2d padding = Eigen::Vector2d::Constant(GRID_PADDING + options.epsilon);
    return {lower - padding, upper + padding};
}

/** The GRID field over fieldRegion within the workspace's box. */
GridTimedEsdf gridField(const TrajectoryOptimizer::Options &options, const SupportTrajectory &support,
                        const world::DynamicEnvironment &environment)
{
    GridTimedEsdf::Options gridOptions;
    gridOptions.resolution = options.gridResolution;
    const auto [lower, upper] = fieldRegion(options, support);
    return GridTimedEsdf(lower.cwiseMax(environment.boundary().lowerCorner()),
                         upper.cwiseMin(environment.boundary().upperCorner()), environment.obstacles(),
                         environment.staticObstacles(), support.times(), gridOptions);
}

/** The ANALYTIC field of the obstacles that come near fieldRegion during the support times: a query within
    GRID_PADDING of the states' box finds every obstacle its hinge can see (within eps of it), and with hundreds of
    obstacles the field's per-slice tables hold only these. */
AnalyticTimedEsdf analyticField(const TrajectoryOptimizer::Options &options, const SupportTrajectory &support,
                                const world::DynamicEnvironment &environment)
{
    AnalyticTimedEsdf::Options fieldOptions;
    fieldOptions.sweptQuery =
        options.sweptSegment ? AnalyticTimedEsdf::SweptQuery::SEGMENT : AnalyticTimedEsdf::SweptQuery::SYNCHRONIZED;
    const auto [lower, upper] = fieldRegion(options, support);
    AnalyticTimedEsdf field(environment.obstacles().near(lower, upper, support.times().front(), support.times().back()),
                            environment.staticObstacles(), fieldOptions);
    std::vector<double> durations(support.size(), 0.0);  // of the motion that leaves each support state
    for (std::size_t i = 0; i + 1 < support.size(); ++i)
        durations[i] = support.times()[i + 1] - support.times()[i];
    field.setSlices(support.times(), durations);
    return field;
}

/** Levenberg-Marquardt with a sparse normal Cholesky solve, silent, single-threaded, stopped by callback. */
ceres::Solver::Options levenbergMarquardtOptions(const TrajectoryOptimizer::Options &options,
                                                 ceres::IterationCallback *callback)
{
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
    solverOptions.callbacks.push_back(callback);
    return solverOptions;
}

Summary::Termination terminationOf(ceres::TerminationType type)
{
    switch (type)
    {
        case ceres::CONVERGENCE:
            return Summary::Termination::CONVERGED;
        case ceres::NO_CONVERGENCE:
            return Summary::Termination::NO_CONVERGENCE;
        case ceres::USER_SUCCESS:
            return Summary::Termination::STOPPED;
        default:
            return Summary::Termination::FAILURE;
    }
}

Summary::Termination terminationOf(ChainLevenbergMarquardt::Result::Termination type)
{
    switch (type)
    {
        case ChainLevenbergMarquardt::Result::Termination::CONVERGED:
            return Summary::Termination::CONVERGED;
        case ChainLevenbergMarquardt::Result::Termination::NO_CONVERGENCE:
            return Summary::Termination::NO_CONVERGENCE;
        case ChainLevenbergMarquardt::Result::Termination::STOPPED:
            return Summary::Termination::STOPPED;
        case ChainLevenbergMarquardt::Result::Termination::FAILURE:
            break;
    }
    return Summary::Termination::FAILURE;
}

/** Solves the problem and records the solver's figures in summary. */
void solve(const ceres::Solver::Options &solverOptions, ceres::Problem *problem, Summary *summary)
{
    const auto solveBegin = Clock::now();
    ceres::Solver::Summary ceresSummary;
    ceres::Solve(solverOptions, problem, &ceresSummary);
    summary->solveMs = msSince(solveBegin);
    summary->iterations = ceresSummary.num_successful_steps + ceresSummary.num_unsuccessful_steps;
    summary->initialCost = ceresSummary.initial_cost;
    summary->finalCost = ceresSummary.final_cost;
    summary->termination = terminationOf(ceresSummary.termination_type);
    summary->message = ceresSummary.message;
    summary->residualEvaluations = ceresSummary.num_residual_evaluations;
    summary->jacobianEvaluations = ceresSummary.num_jacobian_evaluations;
    summary->linearSolveMs = 1e3 * ceresSummary.linear_solver_time_in_seconds;
}

/** The MAP problem of docs/DESIGN.md Section 5 on the support states xi_i = (p_i, v_i), which Ceres optimizes: xi_0
    fixed at the robot's state, the GP prior and the speed limits on every motion between consecutive states, the
    boundary and obstacle hinges on every free position, and the soft end point of a partial input. Each xi_i is one
    4-vector parameter block (p at offset 0, v at 2), and the factors are stacked into one residual block per
    motion, holding the factors of the motion and of the state it arrives at (StackedFactor): the same cost as one
    block per factor, with a sixth of Ceres's per-block work. The blocks are added state by state in a fixed order,
    which fixes Ceres's ordering and so its arithmetic. writeBack() copies the optimized states into the support. */
class MapProblem
{
    /** The share of the speed limit at which the boundary clearance term lets a state's clearance grow from the
        start's and shrink to a held end's. */
    static constexpr double CLEARANCE_SPEED_SHARE = 0.8;

public:
    MapProblem(const TrajectoryOptimizer::Options &options, const TrajectoryOptimizer::Query &query, double speedLimit,
               const TimedEsdf &field, const world::WorkspaceBoundary &boundary, const SupportTrajectory &support)
        : options_(options),
          holdExactly_(query.endCondition == TrajectoryOptimizer::EndCondition::HOLD_EXACTLY),
          speedLimit_(speedLimit),
          field_(field),
          boundary_(boundary),
          startClearance_(boundary.signedDistance(support.positions().front())),
          endClearance_(boundary.signedDistance(support.positions().back())),
          times_(support.times()),
          n_(support.size()),
          prior_(options.qc),
          xi_(n_)
    {
        for (std::size_t i = 0; i < n_; ++i)
            xi_[i] << support.positions()[i], support.velocities()[i];
        xi_[0].tail<2>() = query.startVelocity;
        const Eigen::Vector2d endTarget = support.positions()[n_ - 1];
        if (options_.boundVelocities)
            boundVelocities();
        // One residual block per motion, holding the factors of the state it ends at: half the blocks, the same
        // residuals (Ceres's cost per block is much of an evaluation). Only Ceres's minimizer re-evaluates a point
        // it has just evaluated, so only its blocks remember their last evaluation.
        const bool remember = options_.solver == TrajectoryOptimizer::Solver::CERES;
        for (std::size_t i = 1; i < n_; ++i)
        {
            blocks_.push_back(std::make_unique<StackedFactor>(std::vector<int>{4, 4}, remember));
            addMotion(i, blocks_.back().get());
            if (positionFree(i))
                addState(i, endTarget, blocks_.back().get());
        }
    }

    std::size_t residualBlocks() const { return blocks_.size(); }

    /** Solves with ceres::Solve on a ceres::Problem of the same blocks (xi_0 constant, a SubsetManifold holding an
        exact input's last position, the velocity box as parameter bounds), added state by state in a fixed order,
        which fixes Ceres's ordering and so its arithmetic. */
    void solveWithCeres(const ceres::Solver::Options &solverOptions, Summary *summary)
    {
        ceres::Problem::Options problemOptions;
        problemOptions.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
        ceres::Problem problem(problemOptions);
        for (std::size_t i = 0; i < n_; ++i)
            problem.AddParameterBlock(xi_[i].data(), 4);
        problem.SetParameterBlockConstant(xi_[0].data());
        if (holdExactly_ && n_ > 1)
            problem.SetManifold(xi_[n_ - 1].data(), new ceres::SubsetManifold(4, {0, 1}));
        if (options_.boundVelocities)
            for (std::size_t i = 1; i < n_; ++i)
                for (int k = 2; k < 4; ++k)
                {
                    problem.SetParameterLowerBound(xi_[i].data(), k, -speedLimit_);
                    problem.SetParameterUpperBound(xi_[i].data(), k, speedLimit_);
                }
        for (std::size_t i = 1; i < n_; ++i)
            problem.AddResidualBlock(blocks_[i - 1].get(), nullptr, xi_[i - 1].data(), xi_[i].data());
        solve(solverOptions, &problem, summary);
    }

    /** Solves with ChainLevenbergMarquardt, Ceres's steps on the block-tridiagonal normal equations. */
    void solveWithChain(const ompl::base::PlannerTerminationCondition &ptc, Summary *summary)
    {
        ChainLevenbergMarquardt::Problem chain;
        chain.states = &xi_;
        for (const auto &block : blocks_)
            chain.blocks.push_back(block.get());
        chain.lastPositionFixed = holdExactly_ && n_ > 1;
        if (options_.boundVelocities)
            chain.velocityBound = speedLimit_;
        ChainLevenbergMarquardt::Options chainOptions;
        chainOptions.maxIterations = options_.maxIterations;
        chainOptions.functionTolerance = options_.functionTolerance;
        const auto solveBegin = Clock::now();
        const ChainLevenbergMarquardt::Result result = ChainLevenbergMarquardt(chainOptions).minimize(chain, ptc);
        summary->solveMs = msSince(solveBegin);
        summary->iterations = result.iterations;
        summary->initialCost = result.initialCost;
        summary->finalCost = result.finalCost;
        summary->termination = terminationOf(result.termination);
        summary->message = result.message;
        summary->residualEvaluations = result.residualEvaluations;
        summary->jacobianEvaluations = result.jacobianEvaluations;
        summary->linearSolveMs = result.linearSolveMs;
    }

    /** Copies the optimized positions and velocities into *support (the states it was built from). */
    void writeBack(SupportTrajectory *support) const
    {
        for (std::size_t i = 0; i < n_; ++i)
        {
            support->positions()[i] = xi_[i].head<2>();
            support->velocities()[i] = xi_[i].tail<2>();
        }
    }

private:
    using Input = StackedFactor::Input;
    /** A factor's p and v inputs in a one-state block and in the earlier and later state of a two-state block. */
    static constexpr Input P{0, 0};
    static constexpr Input V{0, 2};
    static constexpr Input P_LATER{1, 0};
    static constexpr Input V_LATER{1, 2};

    /** The per-axis speed limit is a box: hard bounds on every free velocity (the initial guess clamped into it). */
    void boundVelocities()
    {
        for (std::size_t i = 1; i < n_; ++i)
            for (int k = 2; k < 4; ++k)
                xi_[i][k] = std::clamp(xi_[i][k], -speedLimit_, speedLimit_);
    }

    /** The factors of the motion from xi_{i-1} to xi_i, into its block: the GP prior, the velocity hinge (unless
        the velocities are bounded), and, unless both positions are fixed, the speed of the straight motion between
        them and (with sweptChord) its swept obstacle term. */
    void addMotion(std::size_t i, StackedFactor *motion)
    {
        const double dt = times_[i] - times_[i - 1];
        motion->add(GpPriorFactor::create(prior_, dt), {P, V, P_LATER, V_LATER});
        if (!options_.boundVelocities)
            motion->add(VelocityLimitFactor::create(speedLimit_, options_.sigmaVelocity), {V_LATER});
        if (positionFree(i - 1) || positionFree(i))
        {
            motion->add(SegmentSpeedFactor::create(dt, speedLimit_, options_.sigmaVelocity), {P, P_LATER});
            if (options_.sweptFactors && options_.sweptChord)
                motion->add(
                    ChordObstacleFactor::create(&field_, times_[i - 1], dt, options_.epsilon, options_.sigmaObstacle),
                    {P, P_LATER});
        }
    }

    /** The factors of the free state xi_i, into the block of the motion that arrives at it (xi_i is its later
        state): the workspace boundary, the Timed-ESDF at (p_i, t_i), the swept distance of the motion that leaves
        it, and at the end of a partial input the soft end point. */
    void addState(std::size_t i, const Eigen::Vector2d &endTarget, StackedFactor *state)
    {
        // The stiff hinge, and on the same distance the clearance hinge where it asks for more.
        const BoundaryFactor::Hinge stiff{options_.boundaryEpsilon, options_.sigmaBoundary};
        const double clearance = clearanceAt(i);
        state->add(clearance > options_.boundaryEpsilon
                       ? BoundaryFactor::create(boundary_, stiff, {clearance, options_.sigmaBoundaryClearance})
                       : BoundaryFactor::create(boundary_, stiff.eps, stiff.sigma),
                   {P_LATER});
        if (options_.pointFactors)
            state->add(PointObstacleFactor::create(&field_, times_[i], options_.epsilon, options_.sigmaObstacle),
                       {P_LATER});
        if (options_.sweptFactors && !options_.sweptChord && i + 1 < n_)
            state->add(SweptObstacleFactor::create(&field_, times_[i], times_[i + 1] - times_[i], options_.epsilon,
                                                   options_.sigmaObstacle),
                       {P_LATER, V_LATER});
        if (!holdExactly_ && i == n_ - 1)
            state->add(EndPointFactor::create(endTarget, options_.sigmaEnd), {P_LATER});
    }

    bool positionFree(std::size_t i) const { return i > 0 && !(holdExactly_ && i == n_ - 1); }

    /** The boundary clearance state i is asked for (0: none): no more than it can have at CLEARANCE_SPEED_SHARE of
        the speed limit from the start's clearance and, with a held end, to the end's, so that the term shapes how
        the path leaves and reaches the border and never asks for more than the speed limits allow. */
    double clearanceAt(std::size_t i) const
    {
        if (options_.boundaryClearance <= 0.0)
            return 0.0;
        const double reach = CLEARANCE_SPEED_SHARE * speedLimit_;
        double clearance = std::min(options_.boundaryClearance, startClearance_ + reach * (times_[i] - times_[0]));
        if (holdExactly_)
            clearance = std::min(clearance, endClearance_ + reach * (times_[n_ - 1] - times_[i]));
        return clearance;
    }

    const TrajectoryOptimizer::Options &options_;
    const bool holdExactly_;
    const double speedLimit_;
    const TimedEsdf &field_;
    const world::WorkspaceBoundary &boundary_;
    /** The signed distances of the first and last support positions to the border, m. */
    const double startClearance_;
    const double endClearance_;
    const std::vector<double> &times_;
    const std::size_t n_;
    const GpPrior prior_;
    std::vector<Eigen::Vector4d> xi_;
    std::vector<std::unique_ptr<StackedFactor>> blocks_;
};

/** Unpacks the optimized support states into *output (up to the goal, if the query has one) and re-validates them
    with the exact motion validator; the input is returned instead when the solve failed or when the optimized path
    becomes invalid earlier than the input does. */
void unpackAndValidate(const TrajectoryOptimizer::Options &options, const TrajectoryOptimizer::Query &query,
                       const SupportTrajectory &support, Summary *summary, ompl::geometric::PathGeometric *output)
{
    const ompl::geometric::PathGeometric &input = *query.path;
    const double inputEnd = input.getState(input.getStateCount() - 1)->as<spaces::StateTimeSpace::StateType>()->time();
    const double inputInvalid =
        query.inputKnownValid ? std::numeric_limits<double>::infinity() : firstInvalidTime(input);
    summary->inputValid = std::isinf(inputInvalid);
    summary->inputMeanSquaredAcceleration = meanSquaredAcceleration(input, query.startVelocity, options.timeStep);
    if (summary->termination == Summary::Termination::FAILURE)
    {
        *output = input;
        summary->fellBack = true;
    }
    else
    {
        *output = support.toPath(input.getSpaceInformation());
        if (query.goal != nullptr)
            truncateAtGoal(*query.goal, output);
        const double optimizedInvalid = firstInvalidTime(*output);
        summary->optimizedValid = std::isinf(optimizedInvalid);
        if (optimizedInvalid < inputInvalid)
        {
            *output = input;
            summary->fellBack = true;
        }
    }
    summary->outputMeanSquaredAcceleration =
        meanSquaredAcceleration(*output, query.startVelocity, options.timeStep, inputEnd);
}

/** Builds the MAP problem on the support states, solves it, and unpacks and re-validates the result, for any
    field. */
Summary optimizeSupport(const TrajectoryOptimizer::Options &options, const TrajectoryOptimizer::Query &query,
                        SupportTrajectory support, const TimedEsdf &field, const world::WorkspaceBoundary &boundary,
                        const ompl::base::PlannerTerminationCondition &ptc, ompl::geometric::PathGeometric *output,
                        Clock::time_point begin)
{
    Summary summary;
    summary.supportStates = support.size();
    const auto *space = query.path->getSpaceInformation()->getStateSpace()->as<spaces::StateTimeSpace>();
    const double speedLimit = space->getVMax() * (1.0 - options.velocityMargin);
    MapProblem problem(options, query, speedLimit, field, boundary, support);
    summary.residualBlocks = problem.residualBlocks();
    if (options.solver == TrajectoryOptimizer::Solver::CHAIN)
    {
        summary.buildMs = msSince(begin);
        problem.solveWithChain(ptc, &summary);
    }
    else
    {
        TerminationCallback callback(ptc);
        const ceres::Solver::Options solverOptions = levenbergMarquardtOptions(options, &callback);
        std::string optionsError;
        if (!solverOptions.IsValid(&optionsError))
        {
            summary.termination = Summary::Termination::FAILURE;
            summary.message = optionsError;
            returnInput(*query.path, query.startVelocity, options.timeStep, &summary, output);
            summary.totalMs = msSince(begin);
            return summary;
        }
        summary.buildMs = msSince(begin);
        problem.solveWithCeres(solverOptions, &summary);
    }
    problem.writeBack(&support);

    const auto validateBegin = Clock::now();
    unpackAndValidate(options, query, support, &summary, output);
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
    if (!(epsilon >= 0.0 && epsilon <= 10.0))
        return violated(error, "epsilon", epsilon, "in [0, 10]");
    if (!(sigmaObstacle > 0.0) || !std::isfinite(sigmaObstacle))
        return violated(error, "sigmaObstacle", sigmaObstacle, "> 0");
    if (!(boundaryEpsilon >= 0.0) || !std::isfinite(boundaryEpsilon))
        return violated(error, "boundaryEpsilon", boundaryEpsilon, ">= 0");
    if (!(sigmaBoundary > 0.0) || !std::isfinite(sigmaBoundary))
        return violated(error, "sigmaBoundary", sigmaBoundary, "> 0");
    if (!(boundaryClearance >= 0.0) || !std::isfinite(boundaryClearance))
        return violated(error, "boundaryClearance", boundaryClearance, ">= 0");
    if (!(sigmaBoundaryClearance > 0.0) || !std::isfinite(sigmaBoundaryClearance))
        return violated(error, "sigmaBoundaryClearance", sigmaBoundaryClearance, "> 0");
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

double TrajectoryOptimizer::endSlack(const ompl::geometric::PathGeometric &path,
                                     const Eigen::Vector2d &startVelocity) const
{
    const auto *space = path.getSpaceInformation()->getStateSpace()->as<spaces::StateTimeSpace>();
    return options_.timeStep * slackSteps(options_, path, startVelocity, space->getVMax());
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
        throw world::Exception(error);
}

TrajectoryOptimizer::TrajectoryOptimizer() : TrajectoryOptimizer(Options()) {}

Summary TrajectoryOptimizer::optimize(const Query &query, const world::DynamicEnvironment &environment,
                                      const ompl::base::PlannerTerminationCondition &ptc,
                                      ompl::geometric::PathGeometric *output) const
{
    return withSupportStates(options_, query, ptc, output,
                             [&](SupportTrajectory support, Clock::time_point begin)
                             {
                                 if (options_.field == Field::GRID)
                                 {
                                     const GridTimedEsdf field = gridField(options_, support, environment);
                                     return optimizeSupport(options_, query, std::move(support), field,
                                                            environment.boundary(), ptc, output, begin);
                                 }
                                 const AnalyticTimedEsdf field = analyticField(options_, support, environment);
                                 return optimizeSupport(options_, query, std::move(support), field,
                                                        environment.boundary(), ptc, output, begin);
                             });
}

Summary TrajectoryOptimizer::optimize(const Query &query, const TimedEsdf &field,
                                      const world::WorkspaceBoundary &boundary,
                                      const ompl::base::PlannerTerminationCondition &ptc,
                                      ompl::geometric::PathGeometric *output) const
{
    return withSupportStates(
        options_, query, ptc, output,
        [&](SupportTrajectory support, Clock::time_point begin)
        { return optimizeSupport(options_, query, std::move(support), field, boundary, ptc, output, begin); });
}
}  // namespace stplan::optimization
