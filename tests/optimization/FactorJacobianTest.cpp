// Every residual of the back end against central finite differences, with ceres::GradientChecker and with an
// independent central-difference check, on random inputs (STYLE.md Section 7: each residual passes GradientChecker).
#include <ceres/gradient_checker.h>
#include <ceres/numeric_diff_options.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "common/RandomObstacles.h"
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
#include "stplan/world/Exception.h"

using namespace stplan::optimization;
namespace world = stplan::world;

namespace
{
constexpr double RELATIVE_PRECISION = 1e-6;

/** The largest relative difference between the analytic Jacobians and central differences, over all entries whose
    magnitude is not negligible against the block's largest entry. */
double centralDifferenceError(const ceres::CostFunction &cost, std::vector<std::vector<double>> parameters)
{
    const int residuals = cost.num_residuals();
    const auto &sizes = cost.parameter_block_sizes();
    std::vector<const double *> pointers;
    for (auto &block : parameters)
        pointers.push_back(block.data());
    std::vector<std::vector<double>> jacobians;
    std::vector<double *> jacobianPointers;
    for (int size : sizes)
    {
        jacobians.emplace_back(static_cast<std::size_t>(residuals * size));
        jacobianPointers.push_back(jacobians.back().data());
    }
    std::vector<double> r(residuals);
    EXPECT_TRUE(cost.Evaluate(pointers.data(), r.data(), jacobianPointers.data()));
    double worst = 0.0;
    std::vector<double> plus(residuals);
    std::vector<double> minus(residuals);
    for (std::size_t b = 0; b < sizes.size(); ++b)
    {
        double scale = 1e-300;
        for (double entry : jacobians[b])
            scale = std::max(scale, std::abs(entry));
        for (int j = 0; j < sizes[b]; ++j)
        {
            const double x = parameters[b][j];
            const double h = 1e-6 * std::max(1.0, std::abs(x));
            parameters[b][j] = x + h;
            EXPECT_TRUE(cost.Evaluate(pointers.data(), plus.data(), nullptr));
            parameters[b][j] = x - h;
            EXPECT_TRUE(cost.Evaluate(pointers.data(), minus.data(), nullptr));
            parameters[b][j] = x;
            for (int i = 0; i < residuals; ++i)
            {
                const double numeric = (plus[i] - minus[i]) / (2.0 * h);
                const double analytic = jacobians[b][static_cast<std::size_t>(i * sizes[b] + j)];
                worst = std::max(worst, std::abs(numeric - analytic) /
                                            std::max({std::abs(numeric), std::abs(analytic), 1e-3 * scale}));
            }
        }
    }
    return worst;
}

/** The largest relative difference between two Jacobians, entry by entry, where an entry's scale is at least 1e-3
    of the block's largest entry (an exact zero against a rounding residue of 1e-16 is not an error). */
double relativeError(const std::vector<ceres::Matrix> &analytic, const std::vector<ceres::Matrix> &numeric)
{
    double worst = 0.0;
    for (std::size_t b = 0; b < analytic.size(); ++b)
    {
        const double scale = std::max({analytic[b].cwiseAbs().maxCoeff(), numeric[b].cwiseAbs().maxCoeff(), 1e-300});
        const ceres::Matrix difference = (analytic[b] - numeric[b]).cwiseAbs();
        const ceres::Matrix magnitude = analytic[b].cwiseAbs().cwiseMax(numeric[b].cwiseAbs()).cwiseMax(1e-3 * scale);
        worst = std::max(worst, difference.cwiseQuotient(magnitude).maxCoeff());
    }
    return worst;
}

/** Both checks on one input; returns false (after reporting) when either fails. ceres::GradientChecker uses
    Ridders' extrapolation, which starts from a step of ridders_relative_initial_step_size (1e-2 by default): far
    wider than the distance to the hinges' kinks in some random inputs, so it starts at 1e-5 here. */
bool jacobiansAgree(const ceres::CostFunction &cost, const std::vector<std::vector<double>> &parameters)
{
    std::vector<const double *> pointers;
    for (const auto &block : parameters)
        pointers.push_back(block.data());
    ceres::NumericDiffOptions numeric;
    numeric.ridders_relative_initial_step_size = 1e-5;
    const std::vector<const ceres::Manifold *> *euclidean = nullptr;
    ceres::GradientChecker checker(&cost, euclidean, numeric);
    ceres::GradientChecker::ProbeResults results;
    checker.Probe(pointers.data(), RELATIVE_PRECISION, &results);
    EXPECT_TRUE(results.return_value);
    const double ridders = relativeError(results.jacobians, results.numeric_jacobians);
    EXPECT_LT(ridders, RELATIVE_PRECISION) << results.error_log;
    const double central = centralDifferenceError(cost, parameters);
    EXPECT_LT(central, RELATIVE_PRECISION);
    return results.return_value && ridders < RELATIVE_PRECISION && central < RELATIVE_PRECISION;
}

/** Whether the one-sided slopes of a residual over a step of 10 um differ by more than 1 % in any coordinate: a kink
    within about a step, where the difference quotients of jacobiansAgree() do not converge. */
bool nearKink(const ceres::CostFunction &cost, std::vector<std::vector<double>> parameters)
{
    const double h = 1e-5;
    const auto m = static_cast<std::size_t>(cost.num_residuals());
    std::vector<const double *> pointers;
    for (const auto &block : parameters)
        pointers.push_back(block.data());
    std::vector<double> centre(m, 0.0);
    std::vector<double> plus(m, 0.0);
    std::vector<double> minus(m, 0.0);
    cost.Evaluate(pointers.data(), centre.data(), nullptr);
    for (auto &block : parameters)
        for (double &x : block)
        {
            const double original = x;
            x = original + h;
            cost.Evaluate(pointers.data(), plus.data(), nullptr);
            x = original - h;
            cost.Evaluate(pointers.data(), minus.data(), nullptr);
            x = original;
            for (std::size_t r = 0; r < m; ++r)
            {
                const double forward = (plus[r] - centre[r]) / h;
                const double backward = (centre[r] - minus[r]) / h;
                if (std::abs(forward - backward) > 1e-2 * std::max({std::abs(forward), std::abs(backward), 1e-6}))
                    return true;
            }
        }
    return false;
}

std::vector<double> vec2(const Eigen::Vector2d &v)
{
    return {v.x(), v.y()};
}

/** A few random convex and non-convex static polygons in [0, 10]^2. */
world::StaticObstacles randomPolygons(std::mt19937_64 &engine)
{
    std::uniform_real_distribution<double> position(1.0, 9.0);
    std::uniform_real_distribution<double> size(0.3, 1.2);
    world::StaticObstacles polygons;
    for (int k = 0; k < 2; ++k)
    {
        const Eigen::Vector2d c(position(engine), position(engine));
        const double a = size(engine);
        const double b = size(engine);
        polygons.add(
            world::StaticPolygon({c + Eigen::Vector2d(-a, -b), c + Eigen::Vector2d(a, -b), c + Eigen::Vector2d(a, b),
                                  c + Eigen::Vector2d(0.0, 0.2 * b), c + Eigen::Vector2d(-a, b)},
                                 0.1 * k));
    }
    return polygons;
}
}  // namespace

TEST(GpPriorFactor, JacobiansMatchCentralDifferencesOnRandomInputs)
{
    std::mt19937_64 engine(1);
    std::uniform_real_distribution<double> value(-3.0, 3.0);
    std::uniform_real_distribution<double> step(0.02, 0.3);
    std::uniform_real_distribution<double> density(0.01, 5.0);
    for (int trial = 0; trial < 200; ++trial)
    {
        Eigen::Matrix2d qc;
        const double off = 0.3 * value(engine);
        qc << density(engine) + std::abs(off), off, off, density(engine) + std::abs(off);
        const std::unique_ptr<ceres::CostFunction> cost(GpPriorFactor::create(GpPrior(qc), step(engine)));
        std::vector<std::vector<double>> parameters;
        for (int b = 0; b < 4; ++b)
            parameters.push_back({value(engine), value(engine)});
        ASSERT_TRUE(jacobiansAgree(*cost, parameters)) << "trial " << trial;
    }
}

TEST(GpPriorFactor, SquaredResidualIsTwiceThePriorCost)
{
    const GpPrior prior(0.7);
    const double dt = 0.13;
    const std::unique_ptr<ceres::CostFunction> cost(GpPriorFactor::create(prior, dt));
    const double p0[2] = {0.1, -0.4};
    const double v0[2] = {1.2, 0.3};
    const double p1[2] = {0.35, -0.2};
    const double v1[2] = {0.9, 0.8};
    const double *parameters[4] = {p0, v0, p1, v1};
    double r[4];
    ASSERT_TRUE(cost->Evaluate(parameters, r, nullptr));
    GpPrior::Vector4 a;
    a << p0[0], p0[1], v0[0], v0[1];
    GpPrior::Vector4 b;
    b << p1[0], p1[1], v1[0], v1[1];
    EXPECT_NEAR(0.5 * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]), prior.cost(a, b, dt), 1e-9);
}

TEST(PointObstacleFactor, JacobiansMatchCentralDifferencesOnRandomInputs)
{
    std::mt19937_64 engine(2);
    std::uniform_real_distribution<double> position(0.0, 10.0);
    std::uniform_real_distribution<double> time(0.0, 6.0);
    int active = 0;
    for (int trial = 0; trial < 200; ++trial)
    {
        const AnalyticTimedEsdf field(stplan::test::randomObstacles(engine, 8, 0.4), randomPolygons(engine));
        const Eigen::Vector2d p(position(engine), position(engine));
        const double t = time(engine);
        const double eps = trial % 4 == 0 ? 0.2 : 5.0;  // mostly active, sometimes inactive
        const double d = field.distance(p, t, nullptr);
        if (std::abs(d - eps) < 1e-2)
            continue;  // the hinge's kink
        const std::unique_ptr<ceres::CostFunction> cost(PointObstacleFactor::create(&field, t, eps, 0.05));
        active += d < eps ? 1 : 0;
        ASSERT_TRUE(jacobiansAgree(*cost, {vec2(p)})) << "trial " << trial;
    }
    EXPECT_GT(active, 100);
}

TEST(SweptObstacleFactor, JacobiansMatchCentralDifferencesForBothQueries)
{
    std::mt19937_64 engine(3);
    std::uniform_real_distribution<double> position(0.0, 10.0);
    std::uniform_real_distribution<double> velocity(-1.8, 1.8);
    std::uniform_real_distribution<double> time(0.0, 5.5);
    std::uniform_real_distribution<double> duration(0.05, 0.5);
    for (const auto query : {AnalyticTimedEsdf::SweptQuery::SEGMENT, AnalyticTimedEsdf::SweptQuery::SYNCHRONIZED})
    {
        AnalyticTimedEsdf::Options options;
        options.sweptQuery = query;
        for (int trial = 0; trial < 200; ++trial)
        {
            const AnalyticTimedEsdf field(stplan::test::randomObstacles(engine, 8, 0.4), randomPolygons(engine),
                                          options);
            const Eigen::Vector2d p(position(engine), position(engine));
            const Eigen::Vector2d v(velocity(engine), velocity(engine));
            const double t = time(engine);
            const double d = duration(engine);
            // Crossing segments have no gradient (distance 0); the optimizer never needs one there either.
            if (field.sweptDistance(p, v, t, d, nullptr, nullptr) < -0.3)
                continue;
            const std::unique_ptr<ceres::CostFunction> cost(SweptObstacleFactor::create(&field, t, d, 5.0, 0.05));
            ASSERT_TRUE(jacobiansAgree(*cost, {vec2(p), vec2(v)})) << "trial " << trial;
        }
    }
}

TEST(ChordObstacleFactor, JacobiansMatchCentralDifferencesForBothQueries)
{
    std::mt19937_64 engine(13);
    std::uniform_real_distribution<double> position(0.0, 10.0);
    std::uniform_real_distribution<double> step(-0.18, 0.18);
    std::uniform_real_distribution<double> time(0.0, 5.5);
    std::uniform_real_distribution<double> duration(0.05, 0.5);
    int active = 0;
    int checked = 0;
    int kinks = 0;
    for (const auto query : {AnalyticTimedEsdf::SweptQuery::SEGMENT, AnalyticTimedEsdf::SweptQuery::SYNCHRONIZED})
    {
        AnalyticTimedEsdf::Options options;
        options.sweptQuery = query;
        for (int trial = 0; trial < 200; ++trial)
        {
            const AnalyticTimedEsdf field(stplan::test::randomObstacles(engine, 8, 0.4), randomPolygons(engine),
                                          options);
            const Eigen::Vector2d a(position(engine), position(engine));
            const double t = time(engine);
            const double d = duration(engine);
            const Eigen::Vector2d b = a + Eigen::Vector2d(step(engine), step(engine)) * (d / 0.1);
            const double distance = field.sweptDistance(a, (b - a) / d, t, d, nullptr, nullptr);
            if (distance < -0.3)
                continue;  // crossing segments have no gradient, as for SweptObstacleFactor
            active += distance < 5.0 ? 1 : 0;
            const std::unique_ptr<ceres::CostFunction> cost(ChordObstacleFactor::create(&field, t, d, 5.0, 0.05));
            // Where the chord's end b is its closest point, d does not depend on a: that block is rounding residue
            // (g_p = g_v / dt), which no relative comparison can judge. Next to a kink (the nearest obstacle
            // or polygon edge changes, or the closest points meet) the one-sided slopes differ and no difference
            // quotient converges.
            Eigen::Vector2d gp;
            Eigen::Vector2d gv;
            field.sweptDistance(a, (b - a) / d, t, d, &gp, &gv);
            if ((gp - gv / d).norm() < 1e-9 * gp.norm())
                continue;
            if (nearKink(*cost, {vec2(a), vec2(b)}))
            {
                ++kinks;
                continue;
            }
            ++checked;
            ASSERT_TRUE(jacobiansAgree(*cost, {vec2(a), vec2(b)})) << "trial " << trial;
        }
    }
    EXPECT_GT(active, 200);
    EXPECT_GT(checked, 150);
    EXPECT_LT(kinks, checked / 10);
}

TEST(ChordObstacleFactor, IsTheSweptTermOfTheChordVelocity)
{
    std::mt19937_64 engine(14);
    const AnalyticTimedEsdf field(stplan::test::randomObstacles(engine, 8, 0.4), randomPolygons(engine));
    const Eigen::Vector2d a(4.0, 5.0);
    const Eigen::Vector2d b(4.12, 4.95);
    const double t = 1.3;
    const double d = 0.1;
    const std::unique_ptr<ceres::CostFunction> chord(ChordObstacleFactor::create(&field, t, d, 5.0, 0.05));
    const std::unique_ptr<ceres::CostFunction> swept(SweptObstacleFactor::create(&field, t, d, 5.0, 0.05));
    const Eigen::Vector2d v = (b - a) / d;
    const double *chordParameters[] = {a.data(), b.data()};
    const double *sweptParameters[] = {a.data(), v.data()};
    double chordResidual = 0.0;
    double sweptResidual = 0.0;
    ASSERT_TRUE(chord->Evaluate(chordParameters, &chordResidual, nullptr));
    ASSERT_TRUE(swept->Evaluate(sweptParameters, &sweptResidual, nullptr));
    EXPECT_GT(chordResidual, 0.0);
    EXPECT_DOUBLE_EQ(chordResidual, sweptResidual);
}

TEST(PointObstacleFactor, JacobiansMatchCentralDifferencesOnTheGridField)
{
    std::mt19937_64 engine(4);
    std::uniform_real_distribution<double> position(0.5, 9.5);
    std::uniform_real_distribution<double> time(0.0, 2.0);
    GridTimedEsdf::Options options;
    options.resolution = 0.1;
    const GridTimedEsdf field({0.0, 0.0}, {10.0, 10.0}, stplan::test::randomObstacles(engine, 10, 0.4),
                              randomPolygons(engine), {0.0, 0.5, 1.0, 1.5, 2.0}, options);
    int checked = 0;
    for (int trial = 0; trial < 200; ++trial)
    {
        const Eigen::Vector2d p(position(engine), position(engine));
        // The interpolant is smooth inside a cell; keep the finite differences (Ridders' too) inside one.
        const Eigen::Vector2d cell = p / options.resolution - Eigen::Vector2d::Constant(0.5);
        const Eigen::Vector2d fraction = cell - cell.array().floor().matrix();
        if (fraction.minCoeff() < 0.05 || fraction.maxCoeff() > 0.95)
            continue;
        const double t = time(engine);
        const std::unique_ptr<ceres::CostFunction> cost(PointObstacleFactor::create(&field, t, 3.0, 0.05));
        ASSERT_TRUE(jacobiansAgree(*cost, {vec2(p)})) << "trial " << trial;
        ++checked;
    }
    EXPECT_GT(checked, 100);
}

TEST(SweptObstacleFactor, JacobiansMatchCentralDifferencesOnTheGridField)
{
    std::mt19937_64 engine(5);
    std::uniform_real_distribution<double> position(1.0, 9.0);
    std::uniform_real_distribution<double> velocity(-1.8, 1.8);
    GridTimedEsdf::Options options;
    const GridTimedEsdf field({0.0, 0.0}, {10.0, 10.0}, stplan::test::randomObstacles(engine, 10, 0.4),
                              randomPolygons(engine), {0.0, 0.1, 0.2, 0.3, 0.4, 0.5}, options);
    int checked = 0;
    for (int trial = 0; trial < 200; ++trial)
    {
        const Eigen::Vector2d p(position(engine), position(engine));
        const Eigen::Vector2d v(velocity(engine), velocity(engine));
        const double t = 0.1 * (trial % 4) + 0.013;
        const double d = 0.1;
        bool nearCellBorder = false;
        for (int j = 0; j <= options.sweptSamples; ++j)
        {
            const Eigen::Vector2d q = (p + v * d * j / options.sweptSamples) / options.resolution;
            const Eigen::Vector2d cell = q - Eigen::Vector2d::Constant(0.5);
            const Eigen::Vector2d fraction = cell - cell.array().floor().matrix();
            nearCellBorder = nearCellBorder || fraction.minCoeff() < 0.05 || fraction.maxCoeff() > 0.95;
        }
        if (nearCellBorder)
            continue;
        const std::unique_ptr<ceres::CostFunction> cost(SweptObstacleFactor::create(&field, t, d, 3.0, 0.05));
        ASSERT_TRUE(jacobiansAgree(*cost, {vec2(p), vec2(v)})) << "trial " << trial;
        ++checked;
    }
    EXPECT_GT(checked, 30);
}

TEST(VelocityLimitFactor, JacobiansMatchCentralDifferencesOnRandomInputs)
{
    std::mt19937_64 engine(6);
    std::uniform_real_distribution<double> velocity(-3.0, 3.0);
    const std::unique_ptr<ceres::CostFunction> cost(VelocityLimitFactor::create(1.5, 0.01));
    for (int trial = 0; trial < 200; ++trial)
    {
        const std::vector<double> v{velocity(engine), velocity(engine)};
        if (std::abs(std::abs(v[0]) - 1.5) < 1e-4 || std::abs(std::abs(v[1]) - 1.5) < 1e-4)
            continue;  // the hinge's kink
        ASSERT_TRUE(jacobiansAgree(*cost, {v})) << "trial " << trial;
    }
}

TEST(SegmentSpeedFactor, JacobiansMatchCentralDifferencesOnRandomInputs)
{
    std::mt19937_64 engine(7);
    std::uniform_real_distribution<double> position(-1.0, 1.0);
    const double dt = 0.1;
    const std::unique_ptr<ceres::CostFunction> cost(SegmentSpeedFactor::create(dt, 1.5, 0.01));
    for (int trial = 0; trial < 200; ++trial)
    {
        const std::vector<double> p0{position(engine), position(engine)};
        const std::vector<double> p1{p0[0] + 0.3 * position(engine), p0[1] + 0.3 * position(engine)};
        if (std::abs(std::abs(p1[0] - p0[0]) / dt - 1.5) < 1e-3 || std::abs(std::abs(p1[1] - p0[1]) / dt - 1.5) < 1e-3)
            continue;
        ASSERT_TRUE(jacobiansAgree(*cost, {p0, p1})) << "trial " << trial;
    }
}

TEST(BoundaryFactor, JacobiansMatchCentralDifferencesForRectangleAndCircle)
{
    std::mt19937_64 engine(8);
    std::uniform_real_distribution<double> position(-1.0, 11.0);
    const world::WorkspaceBoundary boundaries[] = {world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}),
                                                   world::WorkspaceBoundary::circle({5.0, 5.0}, 5.0)};
    for (const auto &boundary : boundaries)
    {
        const std::unique_ptr<ceres::CostFunction> cost(BoundaryFactor::create(boundary, 1.0, 0.01));
        // The stiff hinge and the softer clearance hinge on the same distance (two residuals).
        const std::unique_ptr<ceres::CostFunction> both(BoundaryFactor::create(boundary, {1.0, 0.01}, {2.0, 0.03}));
        for (int trial = 0; trial < 200; ++trial)
        {
            const Eigen::Vector2d p(position(engine), position(engine));
            // Away from the kinks: the hinges', the rectangle's diagonals and corners.
            const double b = boundary.signedDistance(p);
            if (std::abs(b - 1.0) < 1e-4 || std::abs(b - 2.0) < 1e-4)
                continue;
            const Eigen::Vector2d q = (p - Eigen::Vector2d(5.0, 5.0)).cwiseAbs();
            if (boundary.shape() == world::WorkspaceBoundary::Shape::RECTANGLE &&
                (std::abs(q.x() - q.y()) < 1e-3 || (q.x() > 5.0 - 1e-3 && q.y() > 5.0 - 1e-3) ||
                 std::abs(q.x() - 5.0) < 1e-3 || std::abs(q.y() - 5.0) < 1e-3))
                continue;
            ASSERT_TRUE(jacobiansAgree(*cost, {vec2(p)})) << "trial " << trial;
            ASSERT_TRUE(jacobiansAgree(*both, {vec2(p)})) << "trial " << trial;
        }
    }
}

TEST(EndPointFactor, JacobiansMatchCentralDifferencesOnRandomInputs)
{
    std::mt19937_64 engine(9);
    std::uniform_real_distribution<double> position(-5.0, 5.0);
    for (int trial = 0; trial < 50; ++trial)
    {
        const std::unique_ptr<ceres::CostFunction> cost(
            EndPointFactor::create({position(engine), position(engine)}, 0.1));
        ASSERT_TRUE(jacobiansAgree(*cost, {{position(engine), position(engine)}})) << "trial " << trial;
    }
}

namespace
{
/** One part of a stacked factor and where its parameter blocks sit: (stacked block, offset) per block. */
struct PartLayout
{
    std::unique_ptr<ceres::CostFunction> factor;
    std::vector<StackedFactor::Input> inputs;
};

/** Checks that stacked's residuals and Jacobians are exactly the parts', each at its rows and columns, with zeros
    elsewhere, at the stacked parameters xi. */
void expectStackedIsItsParts(const StackedFactor &stacked, const std::vector<PartLayout> &parts,
                             const std::vector<std::vector<double>> &xi)
{
    const int m = stacked.num_residuals();
    const auto &sizes = stacked.parameter_block_sizes();
    std::vector<const double *> pointers;
    for (const auto &block : xi)
        pointers.push_back(block.data());
    std::vector<double> r(m);
    std::vector<std::vector<double>> jacobians;
    std::vector<double *> jacobianPointers;
    for (const int size : sizes)
        jacobians.emplace_back(static_cast<std::size_t>(m * size), -1.0);
    for (auto &j : jacobians)
        jacobianPointers.push_back(j.data());
    ASSERT_TRUE(stacked.Evaluate(pointers.data(), r.data(), jacobianPointers.data()));
    std::vector<std::vector<bool>> covered;
    for (const int size : sizes)
        covered.emplace_back(static_cast<std::size_t>(m * size), false);
    int row = 0;
    for (const PartLayout &part : parts)
    {
        const int rows = part.factor->num_residuals();
        const auto &partSizes = part.factor->parameter_block_sizes();
        std::vector<const double *> partPointers;
        std::vector<std::vector<double>> partJacobians;
        std::vector<double *> partJacobianPointers;
        for (std::size_t j = 0; j < part.inputs.size(); ++j)
        {
            partPointers.push_back(xi[part.inputs[j].block].data() + part.inputs[j].offset);
            partJacobians.emplace_back(static_cast<std::size_t>(rows * partSizes[j]));
        }
        for (auto &j : partJacobians)
            partJacobianPointers.push_back(j.data());
        std::vector<double> partResiduals(rows);
        ASSERT_TRUE(part.factor->Evaluate(partPointers.data(), partResiduals.data(), partJacobianPointers.data()));
        for (int k = 0; k < rows; ++k)
            EXPECT_EQ(r[row + k], partResiduals[k]);
        for (std::size_t j = 0; j < part.inputs.size(); ++j)
        {
            const int b = part.inputs[j].block;
            for (int k = 0; k < rows; ++k)
                for (int c = 0; c < partSizes[j]; ++c)
                {
                    const std::size_t at = static_cast<std::size_t>((row + k) * sizes[b] + part.inputs[j].offset + c);
                    EXPECT_EQ(jacobians[b][at], partJacobians[j][k * partSizes[j] + c]);
                    covered[b][at] = true;
                }
        }
        row += rows;
    }
    EXPECT_EQ(row, m);
    for (std::size_t b = 0; b < sizes.size(); ++b)
        for (std::size_t at = 0; at < covered[b].size(); ++at)
        {
            if (!covered[b][at])
            {
                EXPECT_EQ(jacobians[b][at], 0.0) << "block " << b << " entry " << at;
            }
        }
}
}  // namespace

TEST(StackedFactor, IsItsPartsSideBySideOnTheTwoStateBlocks)
{
    std::mt19937_64 engine(11);
    std::uniform_real_distribution<double> position(0.0, 10.0);
    std::uniform_real_distribution<double> velocity(-1.8, 1.8);
    const AnalyticTimedEsdf field(stplan::test::randomObstacles(engine, 8, 0.4), randomPolygons(engine));
    const GpPrior prior(3.0);
    const double dt = 0.1;
    int active = 0;
    for (int trial = 0; trial < 200; ++trial)
    {
        const Eigen::Vector2d p0(position(engine), position(engine));
        const Eigen::Vector2d v0(velocity(engine), velocity(engine));
        const Eigen::Vector2d p1 = p0 + dt * Eigen::Vector2d(velocity(engine), velocity(engine));
        const Eigen::Vector2d v1(velocity(engine), velocity(engine));
        const double eps = trial % 2 == 0 ? 0.2 : 5.0;
        // The back end's layout: xi = (p, v), a motion block on (xi_0, xi_1) and a state block on xi_1.
        std::vector<PartLayout> motionParts;
        motionParts.push_back(
            {std::unique_ptr<ceres::CostFunction>(GpPriorFactor::create(prior, dt)), {{0, 0}, {0, 2}, {1, 0}, {1, 2}}});
        motionParts.push_back(
            {std::unique_ptr<ceres::CostFunction>(SegmentSpeedFactor::create(dt, 1.5, 0.003)), {{0, 0}, {1, 0}}});
        motionParts.push_back(
            {std::unique_ptr<ceres::CostFunction>(ChordObstacleFactor::create(&field, 0.5, dt, eps, 0.05)),
             {{0, 0}, {1, 0}}});
        std::vector<PartLayout> stateParts;
        stateParts.push_back(
            {std::unique_ptr<ceres::CostFunction>(PointObstacleFactor::create(&field, 0.6, eps, 0.05)), {{0, 0}}});
        stateParts.push_back(
            {std::unique_ptr<ceres::CostFunction>(SweptObstacleFactor::create(&field, 0.6, dt, eps, 0.05)),
             {{0, 0}, {0, 2}}});
        StackedFactor motion({4, 4});
        motion.add(GpPriorFactor::create(prior, dt), motionParts[0].inputs);
        motion.add(SegmentSpeedFactor::create(dt, 1.5, 0.003), motionParts[1].inputs);
        motion.add(ChordObstacleFactor::create(&field, 0.5, dt, eps, 0.05), motionParts[2].inputs);
        StackedFactor state({4});
        state.add(PointObstacleFactor::create(&field, 0.6, eps, 0.05), stateParts[0].inputs);
        state.add(SweptObstacleFactor::create(&field, 0.6, dt, eps, 0.05), stateParts[1].inputs);
        ASSERT_EQ(motion.num_residuals(), 7);
        ASSERT_EQ(state.num_residuals(), 2);
        ASSERT_EQ(motion.size(), 3U);
        const std::vector<double> xi0{p0.x(), p0.y(), v0.x(), v0.y()};
        const std::vector<double> xi1{p1.x(), p1.y(), v1.x(), v1.y()};
        expectStackedIsItsParts(motion, motionParts, {xi0, xi1});
        expectStackedIsItsParts(state, stateParts, {xi1});
        if (HasFailure())
            FAIL() << "trial " << trial;
        const double *one[1] = {xi1.data()};
        double r[2];
        ASSERT_TRUE(state.Evaluate(one, r, nullptr));
        active += r[0] > 0.0 ? 1 : 0;
    }
    EXPECT_GT(active, 50);
    EXPECT_LT(active, 200);

    // The smooth part of a motion block against finite differences, through the stacked layout.
    StackedFactor prior2({4, 4});
    prior2.add(GpPriorFactor::create(prior, dt), {{0, 0}, {0, 2}, {1, 0}, {1, 2}});
    EXPECT_TRUE(jacobiansAgree(prior2, {{1.0, 2.0, 0.3, -0.4}, {1.05, 1.9, 0.5, -0.2}}));
}

TEST(StackedFactor, RejectsAnInputThatDoesNotFitItsBlock)
{
    StackedFactor factor({4});
    EXPECT_THROW(factor.add(SegmentSpeedFactor::create(0.1, 1.5, 0.003), {{0, 3}, {0, 0}}), stplan::world::Exception);
    EXPECT_THROW(factor.add(EndPointFactor::create(Eigen::Vector2d::Zero(), 0.1), {{1, 0}}), stplan::world::Exception);
    EXPECT_THROW(factor.add(EndPointFactor::create(Eigen::Vector2d::Zero(), 0.1), {}), stplan::world::Exception);
    EXPECT_EQ(factor.size(), 0U);
    EXPECT_EQ(factor.num_residuals(), 0);
}
