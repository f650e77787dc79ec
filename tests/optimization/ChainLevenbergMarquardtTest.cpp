// ChainLevenbergMarquardt against ceres::Solve with the back end's settings, on random nonlinear chains with the
// back end's structure (xi_0 constant, velocity bounds, the last position held), and its edge cases.
#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <gtest/gtest.h>
#include <ompl/base/PlannerTerminationCondition.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "ChainLevenbergMarquardt.h"

namespace
{
using stplan::optimization::ChainLevenbergMarquardt;
using Termination = ChainLevenbergMarquardt::Result::Termination;

/** A motion between xi = (p, v) and the next state over dt: a constant-velocity prior with a nonlinear drift, a
    repulsive bump around an obstacle centre at the later position (a smooth stand-in for the obstacle hinge), and a
    weak pull of the later position towards a target. 7 residuals. */
struct Motion
{
    double dt;
    double cx, cy, tx, ty;
    template <typename T>
    bool operator()(const T *a, const T *b, T *r) const
    {
        using std::exp;
        using std::sin;
        const T w(4.0);
        r[0] = w * (b[0] - a[0] - dt * a[2] - 0.05 * sin(a[1]));
        r[1] = w * (b[1] - a[1] - dt * a[3] - 0.05 * sin(a[0]));
        r[2] = w * (b[2] - a[2]);
        r[3] = w * (b[3] - a[3]);
        const T dx = b[0] - cx;
        const T dy = b[1] - cy;
        r[4] = T(3.0) * exp(-(dx * dx + dy * dy) / T(0.5));
        r[5] = T(0.3) * (b[0] - tx);
        r[6] = T(0.3) * (b[1] - ty);
        return true;
    }
};

struct RandomChain
{
    std::vector<Eigen::Vector4d> states;
    std::vector<std::unique_ptr<ceres::CostFunction>> blocks;
    bool holdLast;
    double bound;
};

RandomChain randomChain(std::mt19937_64 &engine)
{
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    RandomChain chain;
    const int n = 10 + static_cast<int>(60 * unit(engine));
    chain.holdLast = unit(engine) < 0.5;
    chain.bound = unit(engine) < 0.8 ? 0.8 + unit(engine) : std::numeric_limits<double>::infinity();
    const double dt = 0.1;
    const double tx = 4.0 + 4.0 * unit(engine);
    const double ty = 8.0 * unit(engine);
    for (int i = 0; i < n; ++i)
    {
        const double s = static_cast<double>(i) / (n - 1);
        chain.states.emplace_back(s * tx + 0.3 * (unit(engine) - 0.5), s * ty + 0.3 * (unit(engine) - 0.5),
                                  2.0 * (unit(engine) - 0.5), 2.0 * (unit(engine) - 0.5));
    }
    const double cx = 0.5 * tx + 0.5 * (unit(engine) - 0.5);
    const double cy = 0.5 * ty + 0.5 * (unit(engine) - 0.5);
    for (int k = 1; k < n; ++k)
        chain.blocks.emplace_back(new ceres::AutoDiffCostFunction<Motion, 7, 4, 4>(new Motion{dt, cx, cy, tx, ty}));
    return chain;
}

/** ceres::Solve with TrajectoryOptimizer's settings for Solver::CERES. */
double solveWithCeres(RandomChain &chain, int maxIterations, double functionTolerance, int *iterations)
{
    ceres::Problem::Options problemOptions;
    problemOptions.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problemOptions);
    const std::size_t n = chain.states.size();
    for (auto &xi : chain.states)
        problem.AddParameterBlock(xi.data(), 4);
    problem.SetParameterBlockConstant(chain.states[0].data());
    if (chain.holdLast)
        problem.SetManifold(chain.states[n - 1].data(), new ceres::SubsetManifold(4, {0, 1}));
    if (std::isfinite(chain.bound))
        for (std::size_t i = 1; i < n; ++i)
            for (int c = 2; c < 4; ++c)
            {
                problem.SetParameterLowerBound(chain.states[i].data(), c, -chain.bound);
                problem.SetParameterUpperBound(chain.states[i].data(), c, chain.bound);
            }
    for (std::size_t k = 1; k < n; ++k)
        problem.AddResidualBlock(chain.blocks[k - 1].get(), nullptr, chain.states[k - 1].data(),
                                 chain.states[k].data());
    ceres::Solver::Options options;
    options.minimizer_type = ceres::TRUST_REGION;
    options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
    options.max_num_iterations = maxIterations;
    options.function_tolerance = functionTolerance;
    options.num_threads = 1;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    *iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
    return summary.final_cost;
}

ChainLevenbergMarquardt::Problem chainProblem(RandomChain &chain)
{
    ChainLevenbergMarquardt::Problem problem;
    problem.states = &chain.states;
    for (const auto &block : chain.blocks)
        problem.blocks.push_back(block.get());
    problem.lastPositionFixed = chain.holdLast;
    problem.velocityBound = chain.bound;
    return problem;
}

/** Clamps the initial velocities into the box, as the back end does before either solver starts. */
void clampStart(RandomChain *chain)
{
    if (!std::isfinite(chain->bound))
        return;
    for (std::size_t i = 1; i < chain->states.size(); ++i)
        for (int c = 2; c < 4; ++c)
            chain->states[i][c] = std::clamp(chain->states[i][c], -chain->bound, chain->bound);
}
}  // namespace

TEST(ChainLevenbergMarquardt, TakesCeressStepsOnRandomChains)
{
    std::mt19937_64 engine(11);
    const int problems = 200;
    int sameIterations = 0;
    int samePoint = 0;
    int activeBounds = 0;
    double worstCostRatio = 0.0;
    for (int q = 0; q < problems; ++q)
    {
        RandomChain chain = randomChain(engine);
        clampStart(&chain);
        const std::vector<Eigen::Vector4d> start = chain.states;
        int ceresIterations = 0;
        const double ceresCost = solveWithCeres(chain, 50, 1e-8, &ceresIterations);
        const std::vector<Eigen::Vector4d> ceresStates = chain.states;

        chain.states = start;
        ChainLevenbergMarquardt::Options options;
        options.maxIterations = 50;
        options.functionTolerance = 1e-8;
        const auto result = ChainLevenbergMarquardt(options).minimize(chainProblem(chain),
                                                                      ompl::base::plannerNonTerminatingCondition());
        ASSERT_NE(result.termination, Termination::FAILURE) << result.message;
        EXPECT_LE(result.finalCost, result.initialCost);
        // The result is the cost at the returned states, within the box, with xi_0 and a held position untouched.
        double maxDifference = 0.0;
        const std::size_t n = chain.states.size();
        EXPECT_EQ(chain.states[0], start[0]);
        if (chain.holdLast)
        {
            EXPECT_EQ(chain.states[n - 1].head<2>(), start[n - 1].head<2>());
        }
        bool boundActive = false;
        for (std::size_t i = 1; i < n; ++i)
        {
            const double speed = chain.states[i].tail<2>().lpNorm<Eigen::Infinity>();
            EXPECT_LE(speed, chain.bound);
            boundActive = boundActive || speed > chain.bound - 1e-9;
            maxDifference = std::max(maxDifference, (chain.states[i] - ceresStates[i]).lpNorm<Eigen::Infinity>());
        }
        activeBounds += boundActive ? 1 : 0;
        sameIterations += result.iterations == ceresIterations ? 1 : 0;
        samePoint += maxDifference < 1e-6 ? 1 : 0;
        worstCostRatio = std::max(worstCostRatio, result.finalCost / std::max(ceresCost, 1e-12));
    }
    std::printf(
        "[ chain vs ceres ] %d random chains (%d with a velocity bound active at the optimum): same iteration "
        "count %d, same optimum (1e-6) %d, worst final cost ratio %.6f\n",
        problems, activeBounds, sameIterations, samePoint, worstCostRatio);
    EXPECT_GE(activeBounds, problems / 4);  // the projection and the line search are exercised
    // The same algorithm, up to rounding in the factorisation and the line search's later backtracks.
    EXPECT_GE(samePoint, 0.98 * problems);
    EXPECT_GE(sameIterations, 0.95 * problems);
    EXPECT_LE(worstCostRatio, 1.01);
}

TEST(ChainLevenbergMarquardt, StopsAtOnceWhenTheTerminationConditionHasFired)
{
    std::mt19937_64 engine(3);
    RandomChain chain = randomChain(engine);
    clampStart(&chain);
    const std::vector<Eigen::Vector4d> start = chain.states;
    const auto result =
        ChainLevenbergMarquardt(ChainLevenbergMarquardt::Options())
            .minimize(chainProblem(chain), ompl::base::PlannerTerminationCondition([] { return true; }));
    EXPECT_EQ(result.termination, Termination::STOPPED);
    EXPECT_EQ(result.iterations, 1);
    EXPECT_EQ(result.finalCost, result.initialCost);
    EXPECT_EQ(chain.states, start);
}

namespace
{
/** A block whose residual is not finite from a given x on. */
struct Breaks
{
    template <typename T>
    bool operator()(const T *a, const T *b, T *r) const
    {
        using std::sqrt;
        r[0] = b[0] - a[0] - T(1.0);
        r[1] = sqrt(T(0.5) - b[0]);  // NaN beyond x = 0.5
        return true;
    }
};
}  // namespace

TEST(ChainLevenbergMarquardt, RejectsStepsToNonFinitePointsAndFailsCleanlyOnANonFiniteStart)
{
    // Steps towards x = 1 (the first residual's minimum) evaluate to NaN beyond 0.5: they are rejected and the
    // solve ends at a finite point.
    std::vector<Eigen::Vector4d> states{Eigen::Vector4d::Zero(), Eigen::Vector4d(0.1, 0.0, 0.0, 0.0)};
    std::unique_ptr<ceres::CostFunction> block(new ceres::AutoDiffCostFunction<Breaks, 2, 4, 4>(new Breaks));
    ChainLevenbergMarquardt::Problem problem;
    problem.states = &states;
    problem.blocks = {block.get()};
    const auto result = ChainLevenbergMarquardt(ChainLevenbergMarquardt::Options())
                            .minimize(problem, ompl::base::plannerNonTerminatingCondition());
    EXPECT_NE(result.termination, Termination::FAILURE) << result.message;
    EXPECT_LT(states[1][0], 0.5);
    EXPECT_TRUE(std::isfinite(result.finalCost));
    EXPECT_LT(result.finalCost, result.initialCost);

    states[1][0] = 0.9;  // not finite at the start
    const auto broken = ChainLevenbergMarquardt(ChainLevenbergMarquardt::Options())
                            .minimize(problem, ompl::base::plannerNonTerminatingCondition());
    EXPECT_EQ(broken.termination, Termination::FAILURE);
    EXPECT_FALSE(broken.message.empty());
    EXPECT_EQ(states[1][0], 0.9);

    problem.blocks.clear();  // one block per pair of states is required
    const auto malformed = ChainLevenbergMarquardt(ChainLevenbergMarquardt::Options())
                               .minimize(problem, ompl::base::plannerNonTerminatingCondition());
    EXPECT_EQ(malformed.termination, Termination::FAILURE);
    EXPECT_FALSE(malformed.message.empty());
}
