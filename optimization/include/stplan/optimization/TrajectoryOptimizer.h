#pragma once

#include <ompl/base/Goal.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>

#include <Eigen/Core>
#include <cstddef>
#include <string>

#include "stplan/optimization/TimedEsdf.h"
#include "stplan/world/DynamicEnvironment.h"

namespace stplan::optimization
{
/** \brief The back end of Zhu et al. (Section V; docs/DESIGN.md Section 5): the MAP trajectory over a constant-velocity
    GP prior and the Timed-ESDF obstacle likelihood, solved with Ceres, for the path of any state-time planner.

    optimize() resamples the input path into support states xi_i = (p_i, v_i) (SupportTrajectory), and minimises

        sum_i 1/2 |e_i|^2_{Q_i^-1}                              GP prior (GpPrior) between consecutive states
      + sum_i 1/2 max(0, eps - d(p_i, t_i))^2 / sigma^2         Timed-ESDF at each state
      + sum_i 1/2 max(0, eps - d_swept(p_i, v_i, t_i, dt))^2 / sigma^2   extended velocity obstacle between states
      + sum_i 1/2 max(0, eps_b - b(p_i))^2 / sigma_b^2          workspace boundary
      + speed limits per axis: box bounds (or hinges) on v_i, hinges on the straight motion between states
      + 1/2 |p_N - p_end|^2 / sigma_end^2                      only for a partial input (HOLD_SOFTLY)

    with xi_0 = (start position, the robot's current velocity) fixed and, for an exact input (HOLD_EXACTLY), the
    last position fixed at the input's end (which satisfies the goal). Every factor has an analytic Jacobian; the
    normal equations are block tridiagonal (each residual block couples two consecutive states) and are solved by
    Levenberg-Marquardt: Ceres's steps on a block Cholesky factorisation (Solver::CHAIN), or ceres::Solve itself.

    The optimized support states become a PathGeometric of one waypoint per state, which is re-validated with the
    exact motion validator of the input's SpaceInformation (checkMotion on every segment). If it becomes invalid
    earlier than the input does (in particular: invalid where the input was valid), the input is returned instead
    and Summary::fellBack is set.

    The optimizer keeps no state between calls, so one instance may serve any number of them (concurrent calls need
    separate SpaceInformations: OMPL's motion validator counts its checks). Ceres does not appear in this header;
    it is a private dependency of stplan::optimization.

    @par External documentation
    H. Zhu, et al., Online State-Time Trajectory Planning Using Timed-ESDF in Highly Dynamic Environments, Section V;
    M. Mukadam et al., Continuous-time Gaussian process motion planning via probabilistic inference, IJRR 2018. */
class TrajectoryOptimizer
{
public:
    /** \brief How the last support state is held. */
    enum class EndCondition
    {
        /** The last position is fixed at the input's end (an exact solution: it satisfies the goal). */
        HOLD_EXACTLY,
        /** The last position is pulled towards the input's end by a soft factor (a partial solution). */
        HOLD_SOFTLY
    };

    /** \brief Which Timed-ESDF optimize() builds from the environment. */
    enum class Field
    {
        /** AnalyticTimedEsdf: exact, per disc and polygon (the default). */
        ANALYTIC,
        /** GridTimedEsdf: per-slice distance transforms, for arbitrary maps, over the initial guess's bounding box
            padded by 2 m plus eps (within the workspace's box), rebuilt for every solve; its cost grows with that box's
            area, ANALYTIC's with the number of obstacles (measured times: docs/RESULTS.md, "The back end in
            numbers"). */
        GRID
    };

    /** \brief Which Levenberg-Marquardt solves the MAP problem. */
    enum class Solver
    {
        /** stplan's minimizer for the chain of support states: Ceres's trust-region steps, bounds, line search and
            tolerances, on the block-tridiagonal normal equations solved by a block Cholesky factorisation in O(n)
            (the default: it does without Ceres's generic sparse bookkeeping, which a chain does not need). */
        CHAIN,
        /** ceres::Solve with SPARSE_NORMAL_CHOLESKY on the linearSolver library: the reference. */
        CERES
    };

    /** \brief The sparse linear solver of Ceres's Levenberg-Marquardt steps (Solver::CERES only; all exploit the
        block-banded structure). */
    enum class LinearSolver
    {
        /** SPARSE_NORMAL_CHOLESKY with Eigen's simplicial LDL^T: the least overhead on problems this small. */
        EIGEN_SPARSE,
        /** SPARSE_NORMAL_CHOLESKY with SuiteSparse's CHOLMOD. */
        SUITE_SPARSE,
        /** SPARSE_NORMAL_CHOLESKY with CXSparse. */
        CX_SPARSE
    };

    /** \brief Settings; checked by isValid(). The defaults are tuned on the simulation and the ETH/UCY sequences
        (docs/RESULTS.md, "The back end in numbers", has the measurements behind them). */
    struct Options
    {
        /** Nominal spacing of the support states, s, in [0.01, 1]. Finer spacing follows the obstacles more closely,
            with more variables (cost grows linearly). */
        double timeStep{0.1};
        /** Power-spectral density of the GP prior, Qc = qc I, m^2/s^3, positive. Smaller values make
            acceleration dearer: smoother paths that yield less to the obstacle terms, but also a robot that turns
            away from a surprise more slowly (xi_0 carries its current velocity). The default, 3, was chosen for
            success in the closed loop and 1 for smoothness (docs/RESULTS.md, "The back end in numbers"). */
        double qc{3.0};
        /** Safety margin eps beyond each obstacle's safe distance, m, in [0, 10]. Larger margins keep more
            clearance but can push the path off a narrow gap that the front end found; the GRID field's box grows
            with it. */
        double epsilon{0.2};
        /** Standard deviation sigma of the obstacle likelihood, m, positive. Smaller values enforce the margin
            more strictly against the prior. */
        double sigmaObstacle{0.02};
        /** Whether to add the point term d(p_i, t_i) at every support state. */
        bool pointFactors{true};
        /** Whether to add the swept term (extended velocity obstacle) for every motion between support states. */
        bool sweptFactors{true};
        /** Which swept query the analytic field uses (see AnalyticTimedEsdf::SweptQuery): true for the
            paper's segment-against-segment distance, false for the time-synchronised one. */
        bool sweptSegment{true};
        /** Which motion the swept term follows: false for the paper's p_i + v_i s from every free state, true for
            the chord p_i -> p_{i+1} between consecutive states, which is what the closed loop executes and the
            exact motion validator checks, and which gives the first motion (from the fixed xi_0) a term too. */
        bool sweptChord{false};
        /** Margin the support states keep from the workspace border, m, >= 0 (small: start and goal may lie on it). */
        double boundaryEpsilon{0.02};
        /** Standard deviation of the boundary term, m, positive (stiff: leaving the workspace is invalid). */
        double sigmaBoundary{0.001};
        /** Clearance the support states prefer from the workspace border, m, >= 0 (0: none). Beyond the border is
            what the robot does not observe: an obstacle that enters there (a pedestrian whose track starts, an
            obstacle re-entering the simulation's square) is seen first at the border, too late to avoid for a robot
            that moves along it. A soft hinge (c_i - distance) / sigmaBoundaryClearance on every free state, next to
            the stiff boundaryEpsilon one, with c_i = boundaryClearance capped by what the state can reach at 0.8 of
            the speed limit from the start's clearance and, with a held end, to the end's: start and goal may lie on
            the border, and the path leaves it sooner and reaches a goal on it across rather than along it, without
            asking for more speed than the limits allow. */
        double boundaryClearance{0.6};
        /** Standard deviation of the boundary clearance term, m, positive. */
        double sigmaBoundaryClearance{0.03};
        /** The speed limits act at (1 - velocityMargin) vMax per axis, a fraction in [0, 0.5), so that the soft
            hinge on the motion between states stays below the hard limit the motion validator enforces. */
        double velocityMargin{0.02};
        /** Standard deviation of the velocity hinges, m/s, positive. Stiffer hinges violate the limit less at the
            optimum but slow the solver's convergence. */
        double sigmaVelocity{0.003};
        /** Whether the per-axis limit on each v_i is a hard box bound (Ceres parameter bounds; the limit the paper
            states is exactly a box) instead of a VelocityLimitFactor hinge. The motion between states keeps its
            SegmentSpeedFactor hinge either way. With bounds every iterate is within the limit, which a hinge only
            approaches, at the cost of a projected line search in each iteration (measured: docs/RESULTS.md, "The
            back end in numbers"). */
        bool boundVelocities{true};
        /** Standard deviation of the soft end hold for partial solutions, m, positive. Larger values let the end
            drift further from the front end's end point. */
        double sigmaEnd{0.1};
        /** The most extra time the optimizer may take beyond the input's end, s, >= 0. Without slack a trajectory
            that starts slower than the front end's (it must start at the robot's current velocity), or that keeps
            the speed margin, cannot arrive in time. The slack used is what that needs: velocityMargin / (1 -
            velocityMargin) x duration + dv^2 / (2 slackAcceleration vMax), with dv the per-axis change from the
            robot's velocity to the input's first one, capped by endTimeSlack and endTimeSlackFraction x duration,
            in whole time steps. More slack is smoother and safer but arrives later. */
        double endTimeSlack{0.5};
        /** See endTimeSlack; in [0, 1]. */
        double endTimeSlackFraction{0.1};
        /** The acceleration the slack assumes for changing velocity, m/s^2, positive; see endTimeSlack. */
        double slackAcceleration{2.0};
        /** Field the optimizer builds from the environment. */
        Field field{Field::ANALYTIC};
        /** Cell size of the GRID field, m, positive. */
        double gridResolution{0.1};
        /** Levenberg-Marquardt iterations at most, >= 1. */
        int maxIterations{20};
        /** Ceres's relative function tolerance, > 0: the solve stops when an iteration improves the cost by less. */
        double functionTolerance{1e-4};
        /** Minimizer. */
        Solver solver{Solver::CHAIN};
        /** Ceres's linear solver (Solver::CERES only). */
        LinearSolver linearSolver{LinearSolver::EIGEN_SPARSE};

        /** \brief True when every field is in range; otherwise false with a message naming the first bad field
            (if error is not null), in the form of Ceres's Solver::Options::IsValid. */
        bool isValid(std::string *error) const;
    };

    /** \brief The outcome of one optimize() call. */
    struct Summary
    {
        /** \brief How the solver ended. */
        enum class Termination
        {
            /** The function, gradient or parameter tolerance was reached. */
            CONVERGED,
            /** The iteration limit was reached; the last iterate is used. */
            NO_CONVERGENCE,
            /** The termination condition fired during the solve; the last iterate is used. */
            STOPPED,
            /** The solver failed (numerical trouble); the input is returned. */
            FAILURE,
            /** Nothing to optimize (a path of one state, or the termination condition fired before the solve). */
            SKIPPED
        };

        Termination termination{Termination::SKIPPED};
        /** One line: what happened. */
        std::string message;
        /** Levenberg-Marquardt iterations (successful and unsuccessful). */
        int iterations{0};
        /** Evaluations of the residuals alone and of the residuals with their Jacobian (the projected line search
            that the velocity bounds bring evaluates Jacobians too), and the time spent in the linear solves, ms. */
        int residualEvaluations{0};
        int jacobianEvaluations{0};
        double linearSolveMs{0.0};
        /** MAP cost of the initial guess and of the solver's result (1/2 sum of squared residuals). */
        double initialCost{0.0};
        double finalCost{0.0};
        /** Support states and residual blocks of the problem. */
        std::size_t supportStates{0};
        std::size_t residualBlocks{0};
        /** Wall-clock times, ms: building the field and the factors, the solve, the re-validation, and the
            whole call. */
        double buildMs{0.0};
        double solveMs{0.0};
        double validateMs{0.0};
        double totalMs{0.0};
        /** Whether the input path is valid under the exact motion validator. */
        bool inputValid{false};
        /** Whether the optimized path is (before any fallback). */
        bool optimizedValid{false};
        /** Whether the input was returned because the optimized path was worse (see the class comment). */
        bool fellBack{false};
        /** Mean squared acceleration (meanSquaredAcceleration, over the input's duration) of the input and of the
            returned path, m^2/s^4. */
        double inputMeanSquaredAcceleration{0.0};
        double outputMeanSquaredAcceleration{0.0};

        /** \brief One line with the figures above. */
        std::string briefReport() const;
    };

    /** \brief What one optimize() call works on. */
    struct Query
    {
        /** The state-time path to optimize (stplan::spaces::StateTimeSpace states, times increasing); its
            SpaceInformation provides vMax and the exact motion validator. Must not be null. */
        const ompl::geometric::PathGeometric *path{nullptr};
        /** The robot's current velocity, m/s: xi_0 = (the path's first position, startVelocity). */
        Eigen::Vector2d startVelocity{0.0, 0.0};
        /** How the last support state is held. */
        EndCondition endCondition{EndCondition::HOLD_EXACTLY};
        /** If not null, the returned path ends at the first support state that satisfies this goal: what follows
            the arrival does not matter to the task, so it is neither returned nor validated. */
        const ompl::base::Goal *goal{nullptr};
        /** Whether path is the rest of a trajectory this back end returned earlier (a warm start): it keeps the
            end slack it has (none is added), and each support velocity starts from the path's velocity annotations
            (the earlier optimum's v_i) instead of the chord's. */
        bool warmStart{false};
        /** Whether the caller knows that path passes the exact motion validator everywhere (the output of a
            self-validating planner, or a path it has just checked), so that optimize() need not check it again
            before comparing the optimized path with it. */
        bool inputKnownValid{false};
    };

    /** \brief Throws stplan::world::Exception if the options are not valid. */
    explicit TrajectoryOptimizer(const Options &options);
    TrajectoryOptimizer();

    const Options &options() const { return options_; }

    /** \brief Optimizes query.path among the moving discs and static polygons of environment, with the field the
        options select. Writes the returned path (optimized, or the input after a fallback or a failure) to *output,
        which must not be null. The solve stops when ptc fires (the last iterate is then re-validated as usual).
        Never throws. */
    Summary optimize(const Query &query, const world::DynamicEnvironment &environment,
                     const ompl::base::PlannerTerminationCondition &ptc, ompl::geometric::PathGeometric *output) const;

    /** \brief As above with a field of the caller's (any TimedEsdf: e.g. a GridTimedEsdf of a scanned map) and the
        workspace boundary; the validation still uses the path's SpaceInformation. */
    Summary optimize(const Query &query, const TimedEsdf &field, const world::WorkspaceBoundary &boundary,
                     const ompl::base::PlannerTerminationCondition &ptc, ompl::geometric::PathGeometric *output) const;

    /** \brief The extra time after path's end that optimize() gives a (cold) query on it from startVelocity, s
        (Options::endTimeSlack and its companions, in whole support steps). path must have two states or more. */
    double endSlack(const ompl::geometric::PathGeometric &path, const Eigen::Vector2d &startVelocity) const;

    /** \brief "converged", "no_convergence", "stopped", "failure" or "skipped". */
    static const char *terminationName(Summary::Termination termination);

private:
    Options options_;
};
}  // namespace stplan::optimization
