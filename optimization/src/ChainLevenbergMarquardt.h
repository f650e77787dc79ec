#pragma once

#include <ceres/cost_function.h>
#include <ompl/base/PlannerTerminationCondition.h>

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace stplan::optimization
{
/** \brief Levenberg-Marquardt for a least-squares problem on a chain of 4-vector states xi_0 .. xi_{n-1} whose
    residual blocks each couple two consecutive states (block k on xi_{k-1} and xi_k): the back end's MAP problem.

    The normal equations of such a chain are block tridiagonal with 4 x 4 blocks and are solved by a block Cholesky
    factorisation in O(n) without any sparse-matrix machinery. The minimizer follows Ceres 2.1's trust-region
    Levenberg-Marquardt step for step, so that it finds the same iterates up to rounding: Jacobi column scaling
    fixed at the first iteration, the regularisation diag(J^T J) / radius clamped as Ceres clamps it, Ceres's radius
    updates, its projected Armijo line search when there are bounds (cubic interpolation through the start and the
    last trial; Ceres also fits the trial before that, which only matters from a second backtrack on), and its
    parameter, function and gradient tolerances. What it leaves out is what a problem this small and this regular
    does not need: the evaluator's generic block bookkeeping, the sparse symbolic analysis, and the copies between
    them, which were about half of a back-end call (docs/DESIGN.md Section 5.4).

    xi_0 is constant; the last state's position can be held (an exact input); every free velocity coordinate can be
    boxed in [-velocityBound, velocityBound] (Ceres's parameter bounds: each candidate is projected onto the box). */
class ChainLevenbergMarquardt
{
public:
    struct Problem
    {
        /** The states, xi_0 first; the free ones are overwritten with the result. */
        std::vector<Eigen::Vector4d> *states{nullptr};
        /** blocks[k - 1] is the residual block on (xi_{k-1}, xi_k), two parameter blocks of size 4, for k = 1 ..
            n - 1. Not owned; evaluated with a null Jacobian for the constant xi_0. */
        std::vector<const ceres::CostFunction *> blocks;
        /** Whether the last state's position is held fixed. */
        bool lastPositionFixed{false};
        /** The box on every free velocity coordinate; infinity for none (then there is no line search). */
        double velocityBound{std::numeric_limits<double>::infinity()};
    };

    struct Options
    {
        int maxIterations{20};
        double functionTolerance{1e-6};
        /** Ceres's defaults for the rest. */
        double parameterTolerance{1e-8};
        double gradientTolerance{1e-10};
        double initialRadius{1e4};
    };

    struct Result
    {
        enum class Termination
        {
            CONVERGED,
            NO_CONVERGENCE,
            STOPPED,
            FAILURE
        };
        Termination termination{Termination::FAILURE};
        std::string message;
        /** Ceres's count: the iterations, successful and unsuccessful, including the initial evaluation. */
        int iterations{0};
        double initialCost{0.0};
        double finalCost{0.0};
        int residualEvaluations{0};
        int jacobianEvaluations{0};
        double linearSolveMs{0.0};
    };

    explicit ChainLevenbergMarquardt(const Options &options) : options_(options) {}

    /** \brief Minimizes the problem from its states; the termination condition is polled once per iteration (as
        Ceres's iteration callback), and the best iterate is kept whatever ends the solve. */
    Result minimize(const Problem &problem, const ompl::base::PlannerTerminationCondition &ptc) const;

private:
    Options options_;
};
}  // namespace stplan::optimization
