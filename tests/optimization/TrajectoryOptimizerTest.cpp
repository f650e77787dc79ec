#include <gtest/gtest.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "common/SanitizerScale.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/optimization/PathMetrics.h"
#include "stplan/optimization/SupportTrajectory.h"
#include "stplan/optimization/TrajectoryOptimizer.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/planners/reference/StraightLinePlanner.h"
#include "stplan/planners/wrappers/OptimizingPlanner.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/scenarios/YamlScenarioReader.h"
#include "stplan/world/Exception.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/ConstantVelocityPredictor.h"

using stplan::optimization::TrajectoryOptimizer;
using stplan::spaces::StateTimeSpace;
namespace ext = stplan::ext;
namespace world = stplan::world;
namespace scenarios = stplan::scenarios;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
/** The front end whose paths the back end is tested on: ST-FE once it is registered, the straight-line planner
    before (the test is written against the registry, so it switches by itself). */
std::string inputPlanner(const stplan::planners::PlannerRegistry &registry)
{
    return registry.contains("ST-FE") ? "ST-FE" : "Straight";
}

double median(std::vector<double> values)
{
    if (values.empty())
        return 0.0;
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

/** The figures of one batch of optimizations. */
struct Tally
{
    int inputs{0};
    int validInputs{0};
    int validOutputs{0};
    int optimizedValid{0};
    int fallbacks{0};
    int exactInputs{0};
    double inputAcceleration{0.0};
    double outputAcceleration{0.0};
    std::vector<double> reductions;
    std::vector<double> solveMs;
};
/** Straight+TESDF on setup's current query, with the given planner parameters: expects an exact solution from the
    back end itself (no fallback) that passes the exact motion validator; returns it (nothing if no exact solution). */
std::optional<og::PathGeometric> optimizedStraight(const ext::StateTimeSetup &setup,
                                                   const stplan::planners::PlannerRegistry &registry,
                                                   const std::vector<std::pair<std::string, std::string>> &params = {})
{
    const ob::PlannerPtr planner = registry.create("Straight+TESDF", setup.getSpaceInformation());
    for (const auto &[key, value] : params)
        EXPECT_TRUE(planner->params().setParam(key, value)) << key;
    planner->setProblemDefinition(setup.getProblemDefinition());
    if (planner->solve(ob::timedPlannerTerminationCondition(1.0)) != ob::PlannerStatus::EXACT_SOLUTION)
    {
        ADD_FAILURE() << "Straight+TESDF found no exact solution";
        return std::nullopt;
    }
    const og::PathGeometric &output = *setup.getProblemDefinition()->getSolutionPath()->as<og::PathGeometric>();
    const auto &summary = dynamic_cast<const stplan::planners::OptimizingPlanner &>(*planner).getLastSummary();
    EXPECT_FALSE(summary.fellBack) << summary.briefReport();
    EXPECT_TRUE(std::isinf(stplan::optimization::firstInvalidTime(output)));
    std::printf("[ Straight+TESDF ] %s\n", summary.briefReport().c_str());
    return output;
}
}  // namespace

TEST(TrajectoryOptimizer, OptimizedPathsAreValidAsOftenAndSmootherOnThousandSnapshots)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(7);
    const auto registry = stplan::planners::PlannerRegistry::withDefaults();
    const std::string plannerName = inputPlanner(registry);
    const scenarios::ScenarioCatalog catalog(STPLAN_DATA_DIR);
    const TrajectoryOptimizer optimizer;
    const world::ConstantVelocityPredictor predictor;
    const std::vector<std::pair<std::string, int>> scenarios = {{"sim", stplan::test::repetitions(300)},
                                                                {"students001", stplan::test::repetitions(250)},
                                                                {"students003", stplan::test::repetitions(250)},
                                                                {"crowds_zara01", stplan::test::repetitions(100)},
                                                                {"biwi_hotel", stplan::test::repetitions(100)}};
    std::mt19937_64 engine(2024);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Tally total;
    for (const auto &[name, count] : scenarios)
    {
        const scenarios::Scenario scenario = catalog.load(name);
        ext::StateTimeSetup setup(scenario.world.boundary(), scenario.limits);
        const auto &si = setup.getSpaceInformation();
        const double vMax = scenario.limits.vMax;
        Tally tally;
        int attempts = 0;
        while (tally.inputs < count && attempts < 50 * count)
        {
            ++attempts;
            const double t = scenario.trialTimeBegin + unit(engine) * (scenario.trialTimeEnd - scenario.trialTimeBegin);
            setup.setObstacles(predictor.predict(scenario.world.observe(t)));
            // Half of the queries start where the trials start, half anywhere in the workspace.
            Eigen::Vector2d start = scenario.start;
            if (unit(engine) < 0.5)
            {
                const Eigen::Vector2d low = scenario.world.boundary().lowerCorner();
                const Eigen::Vector2d high = scenario.world.boundary().upperCorner();
                start = low + Eigen::Vector2d(unit(engine), unit(engine)).cwiseProduct(high - low);
            }
            const Eigen::Vector2d velocity = vMax * Eigen::Vector2d(unit(engine) - 0.5, unit(engine) - 0.5);
            setup.setQuery(start, velocity, t, scenario.goal);
            if (!si->isValid(setup.getProblemDefinition()->getStartState(0)))
                continue;
            const ob::PlannerPtr planner = registry.create(plannerName, si);
            planner->setProblemDefinition(setup.getProblemDefinition());
            const ob::PlannerStatus status = planner->solve(ob::timedPlannerTerminationCondition(1.0));
            const bool exact = status == ob::PlannerStatus::EXACT_SOLUTION;
            if (!(exact || status == ob::PlannerStatus::APPROXIMATE_SOLUTION) ||
                !setup.getProblemDefinition()->hasSolution())
                continue;
            const auto &input = *setup.getProblemDefinition()->getSolutionPath()->as<og::PathGeometric>();
            if (input.getStateCount() < 2)
                continue;
            og::PathGeometric output(si);
            TrajectoryOptimizer::Query query;
            query.path = &input;
            query.startVelocity = velocity;
            query.endCondition = exact ? TrajectoryOptimizer::EndCondition::HOLD_EXACTLY
                                       : TrajectoryOptimizer::EndCondition::HOLD_SOFTLY;
            query.goal = setup.getProblemDefinition()->getGoal().get();
            const auto summary =
                optimizer.optimize(query, *setup.getEnvironment(), ob::plannerNonTerminatingCondition(), &output);
            ++tally.inputs;
            tally.exactInputs += exact ? 1 : 0;
            const bool inputValid = std::isinf(stplan::optimization::firstInvalidTime(input));
            const bool outputValid = std::isinf(stplan::optimization::firstInvalidTime(output));
            EXPECT_EQ(inputValid, summary.inputValid);
            tally.validInputs += inputValid ? 1 : 0;
            tally.validOutputs += outputValid ? 1 : 0;
            tally.optimizedValid += summary.optimizedValid ? 1 : 0;
            tally.fallbacks += summary.fellBack ? 1 : 0;
            // Never worse: valid wherever the input was valid.
            if (inputValid)
            {
                EXPECT_TRUE(outputValid) << name << " at t = " << t << ": " << summary.briefReport();
            }
            // Both measured the same way, over the input's duration, from the robot's current velocity.
            const double inputEnd = input.getState(input.getStateCount() - 1)->as<StateTimeSpace::StateType>()->time();
            const double a0 = stplan::optimization::meanSquaredAcceleration(input, velocity, 0.1);
            const double a1 = stplan::optimization::meanSquaredAcceleration(output, velocity, 0.1, inputEnd);
            EXPECT_NEAR(a0, summary.inputMeanSquaredAcceleration, 1e-9 * (1.0 + a0));
            EXPECT_NEAR(a1, summary.outputMeanSquaredAcceleration, 1e-9 * (1.0 + a1));
            tally.inputAcceleration += a0;
            tally.outputAcceleration += a1;
            if (a0 > 0.0)
                tally.reductions.push_back(1.0 - a1 / a0);
            tally.solveMs.push_back(summary.totalMs);
        }
        EXPECT_EQ(tally.inputs, count) << name << ": too few queries gave a path";
        std::printf(
            "[ %s ] %s inputs %d (exact %d): valid in %d / out %d (optimized valid %d), fallbacks %d, mean sq. "
            "accel. %.3f -> %.3f m^2/s^4, median reduction %.1f %%, median back end %.2f ms\n",
            name.c_str(), plannerName.c_str(), tally.inputs, tally.exactInputs, tally.validInputs, tally.validOutputs,
            tally.optimizedValid, tally.fallbacks, tally.inputAcceleration / tally.inputs,
            tally.outputAcceleration / tally.inputs, 100.0 * median(tally.reductions), median(tally.solveMs));
        total.inputs += tally.inputs;
        total.exactInputs += tally.exactInputs;
        total.validInputs += tally.validInputs;
        total.validOutputs += tally.validOutputs;
        total.optimizedValid += tally.optimizedValid;
        total.fallbacks += tally.fallbacks;
        total.inputAcceleration += tally.inputAcceleration;
        total.outputAcceleration += tally.outputAcceleration;
        total.reductions.insert(total.reductions.end(), tally.reductions.begin(), tally.reductions.end());
        total.solveMs.insert(total.solveMs.end(), tally.solveMs.begin(), tally.solveMs.end());
    }
    ASSERT_GE(total.inputs, stplan::test::repetitions(1000));
    EXPECT_GE(total.validOutputs, total.validInputs);
    EXPECT_LT(total.outputAcceleration, total.inputAcceleration);
    const double medianReduction = median(total.reductions);
    const double fallbackFraction = static_cast<double>(total.fallbacks) / total.inputs;
    EXPECT_GT(medianReduction, 0.0);
    // The optimizer's own result, before the fallback to the input: at least 95 % valid and at most 5 % fallbacks
    // (docs/RESULTS.md has the measured rate), which leaves room for a tenth of the queries under the sanitizers.
    EXPECT_GE(total.optimizedValid, 0.95 * total.inputs);
    EXPECT_LE(fallbackFraction, 0.05);
    RecordProperty("input_planner", plannerName);
    RecordProperty("inputs", total.inputs);
    RecordProperty("valid_inputs", total.validInputs);
    RecordProperty("valid_outputs", total.validOutputs);
    RecordProperty("invalid_outputs", total.inputs - total.validOutputs);
    RecordProperty("fallbacks", total.fallbacks);
    RecordProperty("fallback_fraction", std::to_string(fallbackFraction));
    RecordProperty("median_accel_reduction", std::to_string(medianReduction));
    RecordProperty("mean_sq_accel_input", std::to_string(total.inputAcceleration / total.inputs));
    RecordProperty("mean_sq_accel_output", std::to_string(total.outputAcceleration / total.inputs));
    RecordProperty("median_back_end_ms", std::to_string(median(total.solveMs)));
    std::printf(
        "[ all ] %s inputs %d: valid in %d / out %d (invalid outputs %d), fallbacks %d (%.1f %%), mean sq. accel. "
        "%.3f -> %.3f m^2/s^4, median reduction %.1f %%, median back end %.2f ms\n",
        plannerName.c_str(), total.inputs, total.validInputs, total.validOutputs, total.inputs - total.validOutputs,
        total.fallbacks, 100.0 * fallbackFraction, total.inputAcceleration / total.inputs,
        total.outputAcceleration / total.inputs, 100.0 * medianReduction, median(total.solveMs));
}

TEST(TrajectoryOptimizer, TheChainSolverReachesCeressOptimaOnSnapshots)
{
    // The default minimizer (Solver::CHAIN) against ceres::Solve (Solver::CERES) on the same ST-FE paths, robot at
    // rest or moving, exact and partial inputs: the same algorithm, so the same optima up to rounding.
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(5);
    const auto registry = stplan::planners::PlannerRegistry::withDefaults();
    const scenarios::ScenarioCatalog catalog(STPLAN_DATA_DIR);
    TrajectoryOptimizer::Options ceresOptions;
    ceresOptions.solver = TrajectoryOptimizer::Solver::CERES;
    const TrajectoryOptimizer chain;
    const TrajectoryOptimizer ceres(ceresOptions);
    ASSERT_EQ(chain.options().solver, TrajectoryOptimizer::Solver::CHAIN);
    const world::ConstantVelocityPredictor predictor;
    std::mt19937_64 engine(99);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int queries = 0;
    int sameOptimum = 0;
    int sameIterations = 0;
    int within1e3 = 0;
    int chainLower = 0;
    int ceresLower = 0;
    std::vector<double> logRatios;
    int chainFallbacks = 0;
    int ceresFallbacks = 0;
    double worstRatio = 0.0;
    for (const std::string name : {"sim", "students003"})
    {
        const scenarios::Scenario scenario = catalog.load(name);
        ext::StateTimeSetup setup(scenario.world.boundary(), scenario.limits);
        const auto &si = setup.getSpaceInformation();
        for (int attempt = 0, found = 0; found < stplan::test::repetitions(100) && attempt < 1000; ++attempt)
        {
            const double t = scenario.trialTimeBegin + unit(engine) * (scenario.trialTimeEnd - scenario.trialTimeBegin);
            setup.setObstacles(predictor.predict(scenario.world.observe(t)));
            const Eigen::Vector2d velocity =
                scenario.limits.vMax * Eigen::Vector2d(unit(engine) - 0.5, unit(engine) - 0.5);
            setup.setQuery(scenario.start, velocity, t, scenario.goal);
            if (!si->isValid(setup.getProblemDefinition()->getStartState(0)))
                continue;
            const ob::PlannerPtr planner = registry.create("ST-FE", si);
            planner->setProblemDefinition(setup.getProblemDefinition());
            const ob::PlannerStatus status = planner->solve(ob::timedPlannerTerminationCondition(1.0));
            if (!setup.getProblemDefinition()->hasSolution())
                continue;
            const auto &input = *setup.getProblemDefinition()->getSolutionPath()->as<og::PathGeometric>();
            if (input.getStateCount() < 2)
                continue;
            ++found;
            TrajectoryOptimizer::Query query;
            query.path = &input;
            query.startVelocity = velocity;
            query.endCondition = status == ob::PlannerStatus::EXACT_SOLUTION
                                     ? TrajectoryOptimizer::EndCondition::HOLD_EXACTLY
                                     : TrajectoryOptimizer::EndCondition::HOLD_SOFTLY;
            query.goal = setup.getProblemDefinition()->getGoal().get();
            og::PathGeometric chainOutput(si);
            og::PathGeometric ceresOutput(si);
            const auto a =
                chain.optimize(query, *setup.getEnvironment(), ob::plannerNonTerminatingCondition(), &chainOutput);
            const auto b =
                ceres.optimize(query, *setup.getEnvironment(), ob::plannerNonTerminatingCondition(), &ceresOutput);
            ++queries;
            EXPECT_NE(a.termination, TrajectoryOptimizer::Summary::Termination::FAILURE) << a.briefReport();
            EXPECT_NEAR(a.initialCost, b.initialCost, 1e-9 * (1.0 + b.initialCost));
            // Whatever the solver, the returned path is valid wherever the input was (the fallback guarantees it).
            if (std::isinf(stplan::optimization::firstInvalidTime(input)))
            {
                EXPECT_TRUE(std::isinf(stplan::optimization::firstInvalidTime(chainOutput))) << a.briefReport();
            }
            const double ratio = a.finalCost / std::max(b.finalCost, 1e-12);
            sameOptimum += std::fabs(ratio - 1.0) < 1e-6 ? 1 : 0;
            within1e3 += std::fabs(ratio - 1.0) < 1e-3 ? 1 : 0;
            chainLower += ratio < 1.0 - 1e-6 ? 1 : 0;
            ceresLower += ratio > 1.0 + 1e-6 ? 1 : 0;
            logRatios.push_back(std::log(ratio));
            sameIterations += a.iterations == b.iterations ? 1 : 0;
            worstRatio = std::max(worstRatio, ratio);
            chainFallbacks += a.fellBack ? 1 : 0;
            ceresFallbacks += b.fellBack ? 1 : 0;
        }
    }
    // The geometric mean of the ratios, trimmed: the most extreme 5 % at each end (at least one) left out, so that one
    // snapshot where the two solvers settle in different nearby optima (the worst below, 3.8, is one such) does not
    // decide it on the sanitizers' 20 snapshots.
    std::sort(logRatios.begin(), logRatios.end());
    const std::size_t trim = std::max<std::size_t>(1, logRatios.size() / 20);
    double meanLog = 0.0;
    for (std::size_t i = trim; i + trim < logRatios.size(); ++i)
        meanLog += logRatios[i] / static_cast<double>(logRatios.size() - 2 * trim);
    std::printf(
        "[ chain vs ceres ] %d snapshots: same final cost (1e-6) %d, within 1e-3 %d, chain lower %d, ceres "
        "lower %d, trimmed geometric mean ratio %.5f, worst %.4f, same iterations %d, fallbacks %d vs %d\n",
        queries, sameOptimum, within1e3, chainLower, ceresLower, std::exp(meanLog), worstRatio, sameIterations,
        chainFallbacks, ceresFallbacks);
    // Measured (200 snapshots, with the boundary clearance term): 99 the same to 1e-6, 143 to 1e-3, chain lower on 62
    // and Ceres on 39, geometric mean ratio 0.994 (untrimmed), 172 with the same iteration count, 9 fallbacks each. The
    // stiff hinges (sigma 1-3 mm) make the problems ill-conditioned enough that rounding in the two factorisations can
    // lead to different nearby optima; neither solver is the better one.
    ASSERT_GE(queries, stplan::test::repetitions(200));
    EXPECT_GE(sameOptimum, 0.3 * queries);
    EXPECT_GE(within1e3, 0.5 * queries);
    EXPECT_GE(sameIterations, 0.6 * queries);
    EXPECT_LE(std::exp(meanLog), 1.02);
    EXPECT_LE(chainFallbacks, ceresFallbacks + queries / 50);
}

TEST(TrajectoryOptimizer, EpsilonIsAtMostTenMetres)
{
    TrajectoryOptimizer::Options options;
    std::string error;
    options.epsilon = 10.0;
    EXPECT_TRUE(options.isValid(&error)) << error;
    options.epsilon = 10.5;
    EXPECT_FALSE(options.isValid(&error));
    EXPECT_NE(error.find("epsilon = 10.5. Violated constraint: in [0, 10]"), std::string::npos) << error;
    options.epsilon = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(options.isValid(&error));
    // The planner's setter throws the same message, naming the option.
    ext::StateTimeSetup setup(world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}), {1.0, 0.3});
    const auto registry = stplan::planners::PlannerRegistry::withDefaults();
    const ob::PlannerPtr planner = registry.create("Straight+TESDF", setup.getSpaceInformation());
    EXPECT_THROW(planner->params().setParam("tesdf_epsilon", "11"), stplan::world::Exception);
    EXPECT_TRUE(planner->params().setParam("tesdf_epsilon", "10"));
}

namespace
{
/** Optimizes, in the 200 m x 200 m square, the straight path from (10, 100) to (190, 100) that takes duration (s)
    and expects the input back as a failure whose message holds what. */
void expectTheInputBackOnAStraightPath(const TrajectoryOptimizer::Options &options, double duration,
                                       const std::string &what)
{
    ext::StateTimeSetup setup(world::WorkspaceBoundary::rectangle({0.0, 0.0}, {200.0, 200.0}), {1.0, 0.3});
    setup.setQuery({10.0, 100.0}, {0.0, 0.0}, 0.0, {190.0, 100.0});
    og::PathGeometric input(setup.getSpaceInformation());
    ob::ScopedState<StateTimeSpace> s(setup.getStateTimeSpace());
    s->set({10.0, 100.0}, {180.0 / duration, 0.0}, 0.0);
    input.append(s.get());
    s->set({190.0, 100.0}, {0.0, 0.0}, duration);
    input.append(s.get());
    TrajectoryOptimizer::Query query;
    query.path = &input;
    og::PathGeometric output(setup.getSpaceInformation());
    const auto summary = TrajectoryOptimizer(options).optimize(query, *setup.getEnvironment(),
                                                               ob::plannerNonTerminatingCondition(), &output);
    EXPECT_EQ(summary.termination, TrajectoryOptimizer::Summary::Termination::FAILURE);
    EXPECT_TRUE(summary.fellBack);
    EXPECT_NE(summary.message.find(what), std::string::npos) << summary.message;
    ASSERT_EQ(output.getStateCount(), input.getStateCount());
    for (std::size_t i = 0; i < input.getStateCount(); ++i)
        EXPECT_TRUE(setup.getStateTimeSpace()->equalStates(output.getState(i), input.getState(i))) << i;
}
}  // namespace

TEST(TrajectoryOptimizer, AGridFieldOverItsCellCapReturnsTheInput)
{
    // 180 s along the square with eps = 10 m: the grid would hold 2000 x 244 cells in each of 1801 slices (about
    // 8.8e8 cells, 7 GB), over the cap of 2e8.
    TrajectoryOptimizer::Options options;
    options.field = TrajectoryOptimizer::Field::GRID;
    options.epsilon = 10.0;
    expectTheInputBackOnAStraightPath(options, 180.0, "more than 2e8");
}

TEST(TrajectoryOptimizer, MoreSupportStatesThanItsCapReturnTheInput)
{
    // 20000 s at 0.1 s: 200000 support states.
    expectTheInputBackOnAStraightPath(TrajectoryOptimizer::Options(), 20000.0, "more than 100000 support states");
}

TEST(TrajectoryOptimizer, KeepsItsSafetyMarginFromAStaticPolygon)
{
    // The straight motion passes 0.1 m below a wall (tests/resources/static_polygon.yaml): valid, but closer than the
    // back end's margin eps. Straight+TESDF must bend it out to eps, and keep it exactly valid.
    const scenarios::Scenario scenario =
        scenarios::YamlScenarioReader().read(STPLAN_TEST_RESOURCES_DIR "/static_polygon.yaml");
    ext::StateTimeSetup setup(scenario.world.boundary(), scenario.limits);
    setup.getEnvironment()->setStaticObstacles(scenario.world.staticObstacles());
    const auto &si = setup.getSpaceInformation();
    const auto registry = stplan::planners::PlannerRegistry::withDefaults();
    const world::StaticObstacles &walls = scenario.world.staticObstacles();
    const double eps = TrajectoryOptimizer::Options().epsilon;
    for (const double speed : {0.0, 1.0})
    {
        setup.setQuery(scenario.start, {speed, 0.0}, 0.0, scenario.goal);
        // The input: straight and valid, 0.1 m from the wall.
        const ob::PlannerPtr straight = registry.create("Straight", si);
        straight->setProblemDefinition(setup.getProblemDefinition());
        ASSERT_EQ(straight->solve(ob::timedPlannerTerminationCondition(1.0)), ob::PlannerStatus::EXACT_SOLUTION);
        const og::PathGeometric input = *setup.getProblemDefinition()->getSolutionPath()->as<og::PathGeometric>();
        EXPECT_NEAR(walls.minimumClearance(stplan::optimization::SupportTrajectory::positionAt(input, 0.0),
                                           stplan::optimization::SupportTrajectory::positionAt(input, 100.0)),
                    0.1, 1e-12);

        setup.setQuery(scenario.start, {speed, 0.0}, 0.0, scenario.goal);
        const std::optional<og::PathGeometric> optimized = optimizedStraight(setup, registry);
        ASSERT_TRUE(optimized);
        const og::PathGeometric &output = *optimized;
        double clearance = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i + 1 < output.getStateCount(); ++i)
            clearance = std::min(
                clearance, walls.minimumClearance(output.getState(i)->as<StateTimeSpace::StateType>()->position(),
                                                  output.getState(i + 1)->as<StateTimeSpace::StateType>()->position()));
        // The hinge is soft (sigma = 2 cm against the prior and the speed limits): eps is kept to within 1 cm.
        EXPECT_GT(clearance, eps - 0.01);
        RecordProperty("static_clearance_m", std::to_string(clearance));
        std::printf("[ static polygon ] start speed %.1f m/s: clearance %.4f m (eps %.2f m)\n", speed, clearance, eps);
    }
}

TEST(TrajectoryOptimizer, BoundaryClearanceLeavesTheBorderAndComesBackOnlyAtTheGoal)
{
    // Start and goal on the left face (tests/resources/along_the_border.yaml): the straight input runs along the
    // border. Without the clearance term the back end keeps it there; with it the middle of the path moves into the
    // workspace; the start stays, the end reaches the goal region. Both outputs must be exactly valid.
    const scenarios::Scenario scenario =
        scenarios::YamlScenarioReader().read(STPLAN_TEST_RESOURCES_DIR "/along_the_border.yaml");
    ext::StateTimeSetup setup(scenario.world.boundary(), scenario.limits);
    setup.setObstacles(world::ConstantVelocityPredictor().predict(scenario.world.observe(0.0)));
    const auto registry = stplan::planners::PlannerRegistry::withDefaults();
    const double clearance = TrajectoryOptimizer::Options().boundaryClearance;
    ASSERT_GT(clearance, 0.1);
    double furthest[2] = {0.0, 0.0};
    for (const double wanted : {0.0, clearance})
    {
        setup.setQuery(scenario.start, {0.0, 0.0}, 0.0, scenario.goal);
        const std::optional<og::PathGeometric> output =
            optimizedStraight(setup, registry, {{"tesdf_boundary_clearance", std::to_string(wanted)}});
        ASSERT_TRUE(output);
        const auto *first = output->getState(0)->as<StateTimeSpace::StateType>();
        const auto *last = output->getState(output->getStateCount() - 1)->as<StateTimeSpace::StateType>();
        EXPECT_NEAR((first->position() - scenario.start).norm(), 0.0, 1e-9);
        EXPECT_TRUE(setup.getProblemDefinition()->getGoal()->isSatisfied(last));
        double &x = furthest[wanted > 0.0 ? 1 : 0];
        for (std::size_t i = 0; i < output->getStateCount(); ++i)
            x = std::max(x, output->getState(i)->as<StateTimeSpace::StateType>()->position().x());
        std::printf("[ border ] clearance %.2f m: furthest from the border %.3f m\n", wanted, x);
    }
    EXPECT_LT(furthest[0], 0.1);
    // A soft hinge against the prior: at least half the clearance (the prior's momentum may carry the bulge past
    // it), and no wandering off.
    EXPECT_GT(furthest[1], 0.5 * clearance);
    EXPECT_LT(furthest[1], 3.0 * clearance);
}
