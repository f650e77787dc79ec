#include "ChainLevenbergMarquardt.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <utility>

namespace stplan::optimization
{
namespace
{
using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;
using Result = ChainLevenbergMarquardt::Result;

/** Ceres 2.1's fixed settings of the trust-region minimizer, the Levenberg-Marquardt strategy and the line search. */
constexpr double MAX_RADIUS = 1e16;
constexpr double MIN_RADIUS = 1e-32;
constexpr double MIN_RELATIVE_DECREASE = 1e-3;
constexpr double MIN_DIAGONAL = 1e-6;
constexpr double MAX_DIAGONAL = 1e32;
constexpr int MAX_CONSECUTIVE_INVALID_STEPS = 5;
constexpr double SUFFICIENT_DECREASE = 1e-4;
constexpr double MAX_STEP_CONTRACTION = 1e-3;
constexpr double MIN_STEP_CONTRACTION = 0.6;
constexpr int MAX_LINE_SEARCH_ITERATIONS = 20;
constexpr double MIN_LINE_SEARCH_STEP = 1e-9;

/** The cost at a point and the normal-equation blocks there: hDiagonal[i] = (J^T J)_ii, hNext[i] = (J^T J)_{i,i+1}
    and gradient[i] = (J^T f)_i for the free states i = 1 .. n-1 (index 0 unused), with the held coordinates' columns
    removed (zero). */
struct Evaluation
{
    std::vector<Vec4> x;
    double cost{0.0};
    bool valid{false};
    std::vector<Mat4> hDiagonal;
    std::vector<Mat4> hNext;
    std::vector<Vec4> gradient;
};

/** One solve: the problem's structure, its scratch space, and the evaluations. */
class Chain
{
public:
    Chain(const ChainLevenbergMarquardt::Problem &problem, Result *result)
        : problem_(problem), n_(problem.states->size()), result_(result)
    {
        std::size_t rows = 0;
        for (const ceres::CostFunction *block : problem_.blocks)
            rows = std::max(rows, static_cast<std::size_t>(block->num_residuals()));
        residuals_.resize(rows);
        earlier_.resize(rows * 4);
        later_.resize(rows * 4);
        held_.assign(n_, Vec4::Ones());
        if (problem_.lastPositionFixed && n_ > 1)
            held_[n_ - 1] << 0.0, 0.0, 1.0, 1.0;
    }

    std::size_t size() const { return n_; }
    bool constrained() const { return std::isfinite(problem_.velocityBound); }
    /** 1 for a free coordinate of state i, 0 for a held one. */
    const Vec4 &freeMask(std::size_t i) const { return held_[i]; }

    /** P(x): every free velocity into its box. */
    void project(std::vector<Vec4> *x) const
    {
        if (!constrained())
            return;
        const double b = problem_.velocityBound;
        for (std::size_t i = 1; i < n_; ++i)
            for (int c = 2; c < 4; ++c)
                (*x)[i][c] = std::clamp((*x)[i][c], -b, b);
    }

    /** *to = P(from + alpha delta), with the arithmetic of Ceres's Plus on a scaled step. */
    void plus(const std::vector<Vec4> &from, double alpha, const std::vector<Vec4> &delta, std::vector<Vec4> *to) const
    {
        to->resize(n_);
        (*to)[0] = from[0];
        for (std::size_t i = 1; i < n_; ++i)
            (*to)[i] = from[i] + alpha * delta[i];
        project(to);
    }

    /** Evaluates every block and its Jacobians at e->x (every point the minimizer tries may become the next
        iterate, and the line search needs its slope); e->valid is false when a block fails or gives a value that
        is not finite. */
    void evaluate(Evaluation *e)
    {
        ++result_->residualEvaluations;
        ++result_->jacobianEvaluations;
        e->hDiagonal.assign(n_, Mat4::Zero());
        e->hNext.assign(n_, Mat4::Zero());
        e->gradient.assign(n_, Vec4::Zero());
        e->valid = false;
        double cost = 0.0;
        for (std::size_t k = 1; k < n_; ++k)
        {
            const ceres::CostFunction *block = problem_.blocks[k - 1];
            const int rows = block->num_residuals();
            const std::array<const double *, 2> parameters{e->x[k - 1].data(), e->x[k].data()};
            std::array<double *, 2> jacobians{k > 1 ? earlier_.data() : nullptr, later_.data()};
            if (!block->Evaluate(parameters.data(), residuals_.data(), jacobians.data()))
                return;
            const Eigen::Map<const Eigen::VectorXd> r(residuals_.data(), rows);
            cost += 0.5 * r.squaredNorm();
            if (k + 1 == n_ && problem_.lastPositionFixed)
                for (int row = 0; row < rows; ++row)
                    later_[4 * row] = later_[4 * row + 1] = 0.0;  // the held position's columns
            // Row by row: fixed-size outer products (a 4 x 4 update per residual) instead of dynamic products.
            const bool withEarlier = k > 1;
            Mat4 &hLater = e->hDiagonal[k];
            Vec4 &gLater = e->gradient[k];
            for (int row = 0; row < rows; ++row)
            {
                const Eigen::Map<const Vec4> b(later_.data() + 4 * row);
                const double ri = residuals_[row];
                hLater.noalias() += b * b.transpose();
                gLater.noalias() += ri * b;
                if (withEarlier)
                {
                    const Eigen::Map<const Vec4> a(earlier_.data() + 4 * row);
                    e->hDiagonal[k - 1].noalias() += a * a.transpose();
                    e->hNext[k - 1].noalias() += a * b.transpose();
                    e->gradient[k - 1].noalias() += ri * a;
                }
            }
            if (!hLater.allFinite() || (withEarlier && !e->hNext[k - 1].allFinite()))
                return;
        }
        e->cost = cost;
        e->valid = std::isfinite(cost);
    }

    /** The max norm of x - P(x - gradient) over the free coordinates (Ceres's projected gradient). */
    double projectedGradientMaxNorm(const Evaluation &e) const
    {
        const double b = problem_.velocityBound;
        double norm = 0.0;
        for (std::size_t i = 1; i < n_; ++i)
            for (int c = 0; c < 4; ++c)
            {
                double stepped = e.x[i][c] - e.gradient[i][c];
                if (c >= 2 && constrained())
                    stepped = std::clamp(stepped, -b, b);
                norm = std::max(norm, std::abs((e.x[i][c] - stepped) * held_[i][c]));
            }
        return norm;
    }

    /** The norm of the free states (Ceres's x_norm over the reduced program's parameters). */
    double norm(const std::vector<Vec4> &x) const
    {
        double squared = 0.0;
        for (std::size_t i = 1; i < n_; ++i)
            squared += x[i].squaredNorm();
        return std::sqrt(squared);
    }

    double dot(const std::vector<Vec4> &a, const std::vector<Vec4> &b) const
    {
        double sum = 0.0;
        for (std::size_t i = 1; i < n_; ++i)
            sum += a[i].dot(b[i]);
        return sum;
    }

private:
    const ChainLevenbergMarquardt::Problem &problem_;
    const std::size_t n_;
    Result *result_;
    std::vector<double> residuals_;
    std::vector<double> earlier_;
    std::vector<double> later_;
    std::vector<Vec4> held_;
};

/** A block Cholesky factorisation of block-tridiagonal systems, its factors kept from one solve to the next (a
    solve per Levenberg-Marquardt iteration, of the same size). */
class BlockTridiagonalCholesky
{
public:
    /** Solves the system with diagonal blocks diagonal[i] and upper blocks next[i] (between i and i + 1), i = 1 ..
        n-1, for rhs; false if a pivot block is not positive definite or the solution is not finite. */
    bool solve(const std::vector<Mat4> &diagonal, const std::vector<Mat4> &next, const std::vector<Vec4> &rhs,
               std::vector<Vec4> *solution);

private:
    std::vector<Eigen::LLT<Mat4>> factors_;
    std::vector<Mat4> coupling_;  // L_i^{-1} next[i]
};

bool BlockTridiagonalCholesky::solve(const std::vector<Mat4> &diagonal, const std::vector<Mat4> &next,
                                     const std::vector<Vec4> &rhs, std::vector<Vec4> *solution)
{
    const std::size_t n = diagonal.size();
    factors_.resize(n);
    coupling_.resize(n);
    std::vector<Eigen::LLT<Mat4>> &factors = factors_;
    std::vector<Mat4> &coupling = coupling_;
    std::vector<Vec4> &z = *solution;
    z.assign(n, Vec4::Zero());
    Mat4 pivot = diagonal[1];
    for (std::size_t i = 1; i < n; ++i)
    {
        factors[i].compute(pivot);
        if (factors[i].info() != Eigen::Success)
            return false;
        z[i] = rhs[i];
        if (i > 1)
            z[i].noalias() -= coupling[i - 1].transpose() * z[i - 1];
        factors[i].matrixL().solveInPlace(z[i]);
        if (i + 1 < n)
        {
            coupling[i] = factors[i].matrixL().solve(next[i]);
            pivot = diagonal[i + 1];
            pivot.noalias() -= coupling[i].transpose() * coupling[i];
        }
    }
    for (std::size_t i = n - 1; i >= 1; --i)
    {
        if (i + 1 < n)
            z[i].noalias() -= coupling[i] * z[i + 1];
        factors[i].matrixU().solveInPlace(z[i]);
        if (!z[i].allFinite())
            return false;
    }
    return true;
}

/** The minimizer of the cubic through (0, f0) with slope g0 and (x, f) with slope g (or, without a valid g, of the
    quadratic through the first two and (x, f)) on [lower, upper], as Ceres's MinimizeInterpolatingPolynomial. */
double interpolatedStep(double f0, double g0, double x, double f, double g, bool slopeValid, double lower, double upper)
{
    double a = 0.0;
    double b = 0.0;
    const double u = f - f0 - g0 * x;
    if (slopeValid)
    {
        a = (g - g0) * x - 2.0 * u;
        a /= x * x * x;
        b = (3.0 * u - (g - g0) * x) / (x * x);
    }
    else
        b = u / (x * x);
    const auto value = [&](double t) { return ((a * t + b) * t + g0) * t + f0; };
    double best = lower;
    double bestValue = value(lower);
    const auto consider = [&](double t)
    {
        if (t > lower && t < upper && std::isfinite(t) && value(t) < bestValue)
        {
            best = t;
            bestValue = value(t);
        }
    };
    if (value(upper) < bestValue)
    {
        best = upper;
        bestValue = value(upper);
    }
    // Stationary points: 3 a t^2 + 2 b t + g0 = 0.
    if (a != 0.0)
    {
        const double discriminant = 4.0 * b * b - 12.0 * a * g0;
        if (discriminant >= 0.0)
        {
            const double root = std::sqrt(discriminant);
            consider((-2.0 * b + root) / (6.0 * a));
            consider((-2.0 * b - root) / (6.0 * a));
        }
    }
    else if (b != 0.0)
        consider(-g0 / (2.0 * b));
    return best;
}

double msSince(std::chrono::steady_clock::time_point begin)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
}

/** The trust-region loop of one minimize call, in Ceres's steps: check whether to go on, compute the
    Levenberg-Marquardt step, evaluate the candidate (with the projected line search under bounds), test the
    tolerances, and accept or reject the step (updating the radius, i.e. the damping). */
class TrustRegionLoop
{
public:
    TrustRegionLoop(const ChainLevenbergMarquardt::Options &options, Chain &chain, Result &result)
        : options_(options),
          chain_(chain),
          result_(result),
          n_(chain.size()),
          scaledDiagonal_(n_, Mat4::Identity()),
          scaledNext_(n_, Mat4::Zero()),
          rhs_(n_, Vec4::Zero()),
          diagonal_(n_, Vec4::Ones()),
          delta_(n_, Vec4::Zero())
    {
    }

    /** Iteration zero: projects `start` onto the box, evaluates it and fixes the Jacobi scaling; false (with the
        result's message) if the evaluation fails. */
    bool initialize(const std::vector<Vec4> &start)
    {
        current_.x = start;
        chain_.project(&current_.x);
        chain_.evaluate(&current_);
        if (!current_.valid)
        {
            result_.message = "Residual and Jacobian evaluation failed.";
            return false;
        }
        result_.initialCost = current_.cost;
        scale_.assign(n_, Vec4::Ones());
        for (std::size_t i = 1; i < n_; ++i)
            for (int c = 0; c < 4; ++c)
                scale_[i][c] = chain_.freeMask(i)[c] / (1.0 + std::sqrt(current_.hDiagonal[i](c, c)));
        xNorm_ = chain_.constrained() ? chain_.norm(current_.x) : -1.0;  // as Ceres: unset until a projection or step
        gradientMaxNorm_ = chain_.projectedGradientMaxNorm(current_);
        best_ = current_.x;
        minimumCost_ = current_.cost;
        radius_ = options_.initialRadius;
        return true;
    }

    /** Runs iterations until a termination, which the result records. */
    void run(const ompl::base::PlannerTerminationCondition &ptc)
    {
        while (true)
        {
            if (finalizeAndStop(ptc))
                break;
            double modelCostChange = 0.0;
            if (!computeStep(&modelCostChange))
            {
                if (++consecutiveInvalid_ >= MAX_CONSECUTIVE_INVALID_STEPS)
                {
                    finish(Result::Termination::FAILURE,
                           "Number of consecutive invalid steps more than max_num_consecutive_invalid_steps.");
                    break;
                }
                shrink();
                continue;
            }
            consecutiveInvalid_ = 0;
            evaluateCandidate();
            const double candidateCost = trial_.valid ? trial_.cost : std::numeric_limits<double>::max();
            if (toleranceReached(candidateCost))
                break;
            acceptOrReject(candidateCost, modelCostChange);
        }
    }

    /** The best iterate and its cost. */
    const std::vector<Vec4> &best() const { return best_; }
    double minimumCost() const { return minimumCost_; }

private:
    void finish(Result::Termination termination, const char *message)
    {
        result_.termination = termination;
        result_.message = message;
    }

    /** A rejected or invalid step: a smaller trust region, shrinking faster each time in a row (Ceres's
        StepRejected). */
    void shrink()
    {
        radius_ /= decreaseFactor_;
        decreaseFactor_ *= 2.0;
    }

    /** Finalizes the last iteration and checks whether to go on (Ceres's order: callbacks, iterations, gradient
        tolerance, trust-region radius); true (with the termination recorded) to stop, else starts an iteration. */
    bool finalizeAndStop(const ompl::base::PlannerTerminationCondition &ptc)
    {
        if (successful_)
        {
            if (current_.cost < minimumCost_ || iteration_ == 0)
            {
                minimumCost_ = current_.cost;
                best_ = current_.x;
            }
        }
        ++result_.iterations;
        if (ptc())
        {
            finish(Result::Termination::STOPPED, "User callback returned SOLVER_TERMINATE_SUCCESSFULLY.");
            return true;
        }
        if (iteration_ >= options_.maxIterations)
        {
            finish(Result::Termination::NO_CONVERGENCE, "Maximum number of iterations reached.");
            return true;
        }
        if (successful_ && gradientMaxNorm_ <= options_.gradientTolerance)
        {
            finish(Result::Termination::CONVERGED, "Gradient tolerance reached.");
            return true;
        }
        if (radius_ <= MIN_RADIUS)
        {
            finish(Result::Termination::CONVERGED, "Minimum trust region radius reached.");
            return true;
        }
        ++iteration_;
        successful_ = false;
        return false;
    }

    /** The Levenberg-Marquardt step on the scaled Jacobian J S: (S J^T J S + diag(clamped diag(S J^T J S)) /
        radius) y = S J^T f, delta = -S y; true if the linear solve succeeds and the model predicts a decrease
        (then in `modelCostChange`). */
    bool computeStep(double *modelCostChange)
    {
        for (std::size_t i = 1; i < n_; ++i)
        {
            scaledDiagonal_[i] = scale_[i].asDiagonal() * current_.hDiagonal[i] * scale_[i].asDiagonal();
            if (i + 1 < n_)
                scaledNext_[i] = scale_[i].asDiagonal() * current_.hNext[i] * scale_[i + 1].asDiagonal();
            rhs_[i] = scale_[i].cwiseProduct(current_.gradient[i]);
            if (!reuseDiagonal_)
                for (int c = 0; c < 4; ++c)
                    diagonal_[i][c] = std::clamp(scaledDiagonal_[i](c, c), MIN_DIAGONAL, MAX_DIAGONAL);
            for (int c = 0; c < 4; ++c)
            {
                if (chain_.freeMask(i)[c] == 0.0)
                    scaledDiagonal_[i](c, c) = 1.0;  // a held coordinate: an empty column, no step
                else
                    scaledDiagonal_[i](c, c) += diagonal_[i][c] / radius_;
            }
        }
        const auto solveBegin = std::chrono::steady_clock::now();
        const bool solved = linearSolver_.solve(scaledDiagonal_, scaledNext_, rhs_, &y_);
        result_.linearSolveMs += msSince(solveBegin);
        reuseDiagonal_ = true;
        *modelCostChange = 0.0;
        if (solved)
        {
            for (std::size_t i = 1; i < n_; ++i)
                delta_[i] = -scale_[i].cwiseProduct(y_[i]);
            // -(J delta)'(f + J delta / 2) = -g'delta - delta' J'J delta / 2
            double quadratic = 0.0;
            for (std::size_t i = 1; i < n_; ++i)
            {
                quadratic += delta_[i].dot(current_.hDiagonal[i] * delta_[i]);
                if (i + 1 < n_)
                    quadratic += 2.0 * delta_[i].dot(current_.hNext[i] * delta_[i + 1]);
            }
            *modelCostChange = -chain_.dot(current_.gradient, delta_) - 0.5 * quadratic;
        }
        return solved && *modelCostChange > 0.0;
    }

    /** The candidate P(x + alpha delta) in trial_: alpha from the projected Armijo line search when there are
        bounds, and P(x + delta) when there are none or the search fails. */
    void evaluateCandidate()
    {
        chain_.plus(current_.x, 1.0, delta_, &trial_.x);
        chain_.evaluate(&trial_);
        if (chain_.constrained())
            lineSearch();
    }

    /** The projected Armijo line search from the evaluated full step in trial_; on failure trial_ is the full step
        again. */
    void lineSearch()
    {
        double maxDelta = 0.0;
        for (std::size_t i = 1; i < n_; ++i)
            maxDelta = std::max(maxDelta, delta_[i].lpNorm<Eigen::Infinity>());
        const double initialSlope = chain_.dot(current_.gradient, delta_);
        bool lineSearchSucceeded = true;
        bool firstKept = false;
        int lineSearchIterations = 0;
        double x = 1.0;
        while (!trial_.valid || trial_.cost > current_.cost + SUFFICIENT_DECREASE * initialSlope * x)
        {
            if (++lineSearchIterations >= MAX_LINE_SEARCH_ITERATIONS)
            {
                lineSearchSucceeded = false;
                break;
            }
            const double lower = MAX_STEP_CONTRACTION * x;
            const double upper = MIN_STEP_CONTRACTION * x;
            double next = std::clamp(x * 0.5, lower, upper);
            if (trial_.valid)
            {
                const double slope = chain_.dot(trial_.gradient, delta_);
                next = interpolatedStep(current_.cost, initialSlope, x, trial_.cost, slope, std::isfinite(slope), lower,
                                        upper);
            }
            if (next * maxDelta < MIN_LINE_SEARCH_STEP)
            {
                lineSearchSucceeded = false;
                break;
            }
            if (!firstKept)
            {
                std::swap(firstTrial_, trial_);  // the candidate if the search fails
                firstKept = true;
            }
            x = next;
            chain_.plus(current_.x, x, delta_, &trial_.x);
            chain_.evaluate(&trial_);
        }
        if (!lineSearchSucceeded && firstKept)
            std::swap(firstTrial_, trial_);
    }

    /** Ceres's parameter and function tolerances, which end the solve at the best iterate so far; true (with the
        termination recorded) if one is reached. */
    bool toleranceReached(double candidateCost)
    {
        double stepNorm = 0.0;
        for (std::size_t i = 1; i < n_; ++i)
            stepNorm += (current_.x[i] - trial_.x[i]).squaredNorm();
        stepNorm = std::sqrt(stepNorm);
        if (stepNorm <= options_.parameterTolerance * (xNorm_ + options_.parameterTolerance))
        {
            finish(Result::Termination::CONVERGED, "Parameter tolerance reached.");
            return true;
        }
        if (std::fabs(current_.cost - candidateCost) <= options_.functionTolerance * current_.cost)
        {
            finish(Result::Termination::CONVERGED, "Function tolerance reached.");
            return true;
        }
        return false;
    }

    /** Accepts the candidate if its actual decrease is a large enough part of the model's (then the radius grows
        with the step's quality and the diagonal is recomputed), else shrinks the radius. */
    void acceptOrReject(double candidateCost, double modelCostChange)
    {
        const double quality =
            trial_.valid ? (current_.cost - candidateCost) / modelCostChange : std::numeric_limits<double>::lowest();
        if (quality > MIN_RELATIVE_DECREASE)
        {
            std::swap(current_, trial_);
            xNorm_ = chain_.norm(current_.x);
            gradientMaxNorm_ = chain_.projectedGradientMaxNorm(current_);
            successful_ = true;
            radius_ = std::min(MAX_RADIUS, radius_ / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * quality - 1.0, 3)));
            decreaseFactor_ = 2.0;
            reuseDiagonal_ = false;
        }
        else
            shrink();
    }

    const ChainLevenbergMarquardt::Options &options_;
    Chain &chain_;
    Result &result_;
    const std::size_t n_;
    Evaluation current_;
    std::vector<Vec4> scale_;
    double xNorm_{-1.0};
    double gradientMaxNorm_{0.0};
    std::vector<Vec4> best_;
    double minimumCost_{0.0};
    double radius_{0.0};
    double decreaseFactor_{2.0};
    bool reuseDiagonal_{false};
    int consecutiveInvalid_{0};
    int iteration_{0};
    bool successful_{true};
    std::vector<Mat4> scaledDiagonal_;
    std::vector<Mat4> scaledNext_;
    std::vector<Vec4> rhs_;
    std::vector<Vec4> diagonal_;
    std::vector<Vec4> y_;
    std::vector<Vec4> delta_;
    BlockTridiagonalCholesky linearSolver_;
    Evaluation trial_;
    Evaluation firstTrial_;
};
}  // namespace

Result ChainLevenbergMarquardt::minimize(const Problem &problem,
                                         const ompl::base::PlannerTerminationCondition &ptc) const
{
    Result result;
    std::vector<Vec4> &states = *problem.states;
    if (states.size() < 2 || problem.blocks.size() + 1 != states.size())
    {
        result.message = "a chain needs one residual block per pair of consecutive states";
        return result;
    }
    Chain chain(problem, &result);
    const std::size_t n = chain.size();
    TrustRegionLoop loop(options_, chain, result);
    if (!loop.initialize(states))
        return result;
    loop.run(ptc);
    const std::vector<Vec4> &best = loop.best();
    for (std::size_t i = 1; i < n; ++i)
        states[i] = best[i];
    result.finalCost = loop.minimumCost();
    return result;
}
}  // namespace stplan::optimization
