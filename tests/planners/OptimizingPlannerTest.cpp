#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "common/PlannerFixtures.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/optimization/PathMetrics.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/planners/reference/StraightLinePlanner.h"
#include "stplan/planners/wrappers/OptimizingPlanner.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

using namespace stplan::test;
using stplan::planners::OptimizingPlanner;
using stplan::planners::PlannerRegistry;
namespace ext = stplan::ext;
namespace world = stplan::world;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
bool endsWith(const std::string &text, const std::string &suffix)
{
    return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::shared_ptr<ext::StateTimeSetup> crossingSetup()
{
    // An obstacle that crosses the straight line well behind the robot: the straight motion is valid.
    auto setup = makeSquareSetup(world::MovingObstacles({movingDisc(1, {2.0, 9.0}, {0.0, -1.0})}));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    return setup;
}

/** Registers the straight-line planner under name, as a user registers a planner of their own. */
void addStraightLineAs(PlannerRegistry &registry, const std::string &name, const std::string &description)
{
    registry.add(
        name,
        [](const ob::SpaceInformationPtr &si) { return std::make_shared<stplan::planners::StraightLinePlanner>(si); },
        description);
}
}  // namespace

TEST(PlannerRegistry, EveryPlannerHasATesdfVariantAndStIsStFeTesdf)
{
    const PlannerRegistry registry = PlannerRegistry::withDefaults();
    const std::vector<std::string> names = registry.names();
    for (const std::string &name : names)
    {
        if (endsWith(name, "+TESDF") || name == "ST")
        {
            EXPECT_FALSE(registry.contains(name + "+TESDF")) << "a variant of a variant: " << name;
            continue;
        }
        EXPECT_TRUE(registry.contains(name + "+TESDF")) << name;
    }
    EXPECT_EQ(registry.contains("ST"), registry.contains("ST-FE"));
}

TEST(PlannerRegistry, AddOptimizedVariantsCoversPlannersAddedLaterAndIsIdempotent)
{
    PlannerRegistry registry;
    addStraightLineAs(registry, "Mine", "a user's planner");
    registry.addOptimizedVariants();
    EXPECT_TRUE(registry.contains("Mine+TESDF"));
    EXPECT_FALSE(registry.contains("ST"));  // no ST-FE, no ST
    const std::size_t count = registry.names().size();
    registry.addOptimizedVariants();
    EXPECT_EQ(registry.names().size(), count);
    addStraightLineAs(registry, "ST-FE", "a stand-in");
    registry.addOptimizedVariants();
    EXPECT_TRUE(registry.contains("ST-FE+TESDF"));
    EXPECT_TRUE(registry.contains("ST"));
    const auto setup = crossingSetup();
    EXPECT_EQ(registry.create("ST", setup->getSpaceInformation())->getName(), "ST");
}

TEST(OptimizingPlanner, ForwardsTheInnerParametersAndDeclaresItsOwn)
{
    const auto setup = crossingSetup();
    const PlannerRegistry registry = PlannerRegistry::withDefaults();
    for (const std::string inner : {"Straight", "RRTConnect"})
    {
        if (!registry.contains(inner))
            continue;
        const ob::PlannerPtr plain = registry.create(inner, setup->getSpaceInformation());
        const ob::PlannerPtr optimized = registry.create(inner + "+TESDF", setup->getSpaceInformation());
        std::vector<std::string> innerNames;
        plain->params().getParamNames(innerNames);
        for (const std::string &name : innerNames)
            EXPECT_TRUE(optimized->params().hasParam(name)) << inner << ": " << name;
        for (const char *name :
             {"tesdf_qc", "tesdf_epsilon", "tesdf_sigma", "tesdf_time_step", "tesdf_iterations", "tesdf_end_slack",
              "tesdf_slack_acceleration", "tesdf_swept", "tesdf_field", "tesdf_warm_start"})
            EXPECT_TRUE(optimized->params().hasParam(name)) << name;
        EXPECT_TRUE(optimized->params().setParam("tesdf_epsilon", "0.35"));
        EXPECT_EQ(dynamic_cast<OptimizingPlanner &>(*optimized).getEpsilon(), 0.35);
        EXPECT_THROW(dynamic_cast<OptimizingPlanner &>(*optimized).setQc(-1.0), stplan::world::Exception);
        EXPECT_THROW(dynamic_cast<OptimizingPlanner &>(*optimized).setField("voxels"), stplan::world::Exception);
        EXPECT_EQ(dynamic_cast<OptimizingPlanner &>(*optimized).getEpsilon(),
                  0.35);  // a rejected value changes nothing
    }
}

TEST(OptimizingPlanner, SolveRunsTheInnerPlannerThenTheBackEndAndReportsBoth)
{
    const auto setup = crossingSetup();
    const auto &si = setup->getSpaceInformation();
    auto planner = std::make_shared<OptimizingPlanner>(si, std::make_shared<stplan::planners::StraightLinePlanner>(si),
                                                       "Straight+TESDF");
    setup->setPlanner(planner);
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    const og::PathGeometric &path = setup->getSolutionPath();
    EXPECT_GT(path.getStateCount(), 2u);  // one waypoint per support state, not the inner planner's two
    EXPECT_TRUE(std::isinf(stplan::optimization::firstInvalidTime(path)));
    EXPECT_TRUE(path.check());
    const auto &summary = planner->getLastSummary();
    EXPECT_TRUE(summary.inputValid);
    EXPECT_FALSE(summary.fellBack) << summary.briefReport();
    EXPECT_LT(summary.outputMeanSquaredAcceleration, summary.inputMeanSquaredAcceleration);
    EXPECT_GT(planner->getLastFrontEndMs(), 0.0);
    EXPECT_GT(planner->getLastBackEndMs(), 0.0);
    EXPECT_EQ(planner->getOptimizedCount(), 1u);
    EXPECT_EQ(planner->getFallbackCount(), 0u);
    // The solution is the decorator's, and it starts where and when the start state is (its velocity annotation is
    // that of the motion leaving it).
    EXPECT_EQ(setup->getProblemDefinition()->getSolutionCount(), 1u);
    const auto *first = path.getState(0)->as<stplan::spaces::StateTimeSpace::StateType>();
    const auto *start =
        setup->getProblemDefinition()->getStartState(0)->as<stplan::spaces::StateTimeSpace::StateType>();
    EXPECT_EQ(first->position(), start->position());
    EXPECT_EQ(first->time(), start->time());
    ob::PlannerData data(si);
    planner->getPlannerData(data);
    EXPECT_EQ(data.numVertices(), 2u);  // the inner planner's data
}

TEST(OptimizingPlanner, ReturnsTheInnerStatusWhenItFindsNothing)
{
    const auto setup = crossingSetup();
    setup->setObstacles(world::MovingObstacles({movingDisc(2, {5.0, 5.0}, {0.0, 0.0})}));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    const auto &si = setup->getSpaceInformation();
    auto planner = std::make_shared<OptimizingPlanner>(si, std::make_shared<stplan::planners::StraightLinePlanner>(si),
                                                       "Straight+TESDF");
    setup->setPlanner(planner);
    EXPECT_EQ(setup->solve(1.0), ob::PlannerStatus::ABORT);
    EXPECT_EQ(planner->getLastBackEndMs(), 0.0);
    EXPECT_EQ(planner->getOptimizedCount(), 0u);
}

TEST(OptimizingPlanner, AddsBackEndPropertiesToOmplBenchmarkRuns)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const auto setup = crossingSetup();
    const auto &si = setup->getSpaceInformation();
    ompl::tools::Benchmark benchmark(*setup, "back end");
    benchmark.addPlanner(std::make_shared<OptimizingPlanner>(
        si, std::make_shared<stplan::planners::StraightLinePlanner>(si), "Straight+TESDF"));
    benchmark.addPlanner(std::make_shared<stplan::planners::StraightLinePlanner>(si));
    benchmark.setPostRunEvent(&OptimizingPlanner::addRunProperties);
    ompl::tools::Benchmark::Request request(1.0, 1000.0, 2);
    request.displayProgress = false;
    request.saveConsoleOutput = false;
    benchmark.benchmark(request);
    const auto &experiment = benchmark.getRecordedExperimentData();
    ASSERT_EQ(experiment.planners.size(), 2u);
    const auto &optimized = experiment.planners[0];
    ASSERT_EQ(optimized.runs.size(), 2u);
    for (const auto &run : optimized.runs)
    {
        for (const char *key : {"front_end_time_s REAL", "back_end_time_s REAL", "back_end_cost REAL",
                                "back_end_iterations INTEGER", "back_end_fallback BOOLEAN"})
            EXPECT_EQ(run.count(key), 1u) << key;
        for (const auto &[key, value] : run)
        {
            const bool typed = endsWith(key, " REAL") || endsWith(key, " INTEGER") || endsWith(key, " BOOLEAN") ||
                               endsWith(key, " ENUM") || endsWith(key, " VARCHAR(128)");
            EXPECT_TRUE(typed) << key;
        }
        EXPECT_GT(std::stod(run.at("back_end_time_s REAL")), 0.0);
        EXPECT_EQ(run.at("back_end_fallback BOOLEAN"), "0");
    }
    // Other planners' runs are left alone.
    EXPECT_EQ(experiment.planners[1].runs.at(0).count("back_end_time_s REAL"), 0u);
}

namespace
{
/** One closed-loop style call: a fresh query on the setup, then planner.solve(). */
ob::PlannerStatus solveFrom(ext::StateTimeSetup &setup, OptimizingPlanner &planner, const Eigen::Vector2d &position,
                            const Eigen::Vector2d &velocity, double time)
{
    setup.setQuery(position, velocity, time, {10.0, 5.0});
    planner.clear();
    planner.setProblemDefinition(setup.getProblemDefinition());
    return planner.solve(ob::timedPlannerTerminationCondition(1.0));
}

og::PathGeometric solutionOf(const ext::StateTimeSetup &setup)
{
    return *setup.getProblemDefinition()->getSolutionPath()->as<og::PathGeometric>();
}
}  // namespace

TEST(OptimizingPlanner, AWarmStartContinuesThePreviousTrajectoryInFewerIterations)
{
    // Two discs the straight line meets: the back end has work to do, and the previous optimum is a good guess.
    auto setup = makeSquareSetup(
        world::MovingObstacles({movingDisc(1, {4.0, 8.0}, {0.0, -1.0}), movingDisc(2, {7.0, 2.0}, {0.0, 1.0})}));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    const PlannerRegistry registry = PlannerRegistry::withDefaults();
    const auto &si = setup->getSpaceInformation();
    const auto warm = std::dynamic_pointer_cast<OptimizingPlanner>(registry.create("ST", si));
    const auto cold = std::dynamic_pointer_cast<OptimizingPlanner>(registry.create("ST", si));
    ASSERT_TRUE(warm && cold);
    EXPECT_TRUE(warm->getWarmStart());  // on by default
    EXPECT_TRUE(cold->params().setParam("tesdf_warm_start", "0"));
    EXPECT_FALSE(cold->getWarmStart());

    ASSERT_EQ(solveFrom(*setup, *warm, {0.0, 5.0}, {0.0, 0.0}, 0.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_FALSE(warm->getLastWarmStarted());  // nothing to continue yet
    const og::PathGeometric first = solutionOf(*setup);
    ASSERT_GT(first.getStateCount(), 3u);

    // The robot has executed the first support step: the next query starts on the trajectory.
    using State = stplan::spaces::StateTimeSpace::StateType;
    const auto *a = first.getState(0)->as<State>();
    const auto *b = first.getState(1)->as<State>();
    const Eigen::Vector2d chordVelocity = (b->position() - a->position()) / (b->time() - a->time());
    ASSERT_EQ(solveFrom(*setup, *warm, b->position(), chordVelocity, b->time()), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(warm->getLastWarmStarted());
    EXPECT_EQ(warm->getWarmStartCount(), 1u);
    const og::PathGeometric continued = solutionOf(*setup);
    EXPECT_TRUE(std::isinf(stplan::optimization::firstInvalidTime(continued)));
    EXPECT_TRUE(
        setup->getProblemDefinition()->getGoal()->isSatisfied(continued.getState(continued.getStateCount() - 1)));
    const int warmIterations = warm->getLastSummary().iterations;

    ASSERT_EQ(solveFrom(*setup, *cold, b->position(), chordVelocity, b->time()), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_FALSE(cold->getLastWarmStarted());
    EXPECT_LT(warmIterations, cold->getLastSummary().iterations)
        << "warm " << warm->getLastSummary().briefReport() << "\ncold " << cold->getLastSummary().briefReport();
    // The continued trajectory does not arrive later than the one it continues.
    EXPECT_LE(continued.getState(continued.getStateCount() - 1)->as<State>()->time(),
              first.getState(first.getStateCount() - 1)->as<State>()->time() + 1e-9);
}

TEST(OptimizingPlanner, AQueryThatDoesNotContinueTheTrajectoryStartsCold)
{
    auto setup = makeSquareSetup(world::MovingObstacles({movingDisc(1, {4.0, 8.0}, {0.0, -1.0})}));
    const PlannerRegistry registry = PlannerRegistry::withDefaults();
    const auto planner =
        std::dynamic_pointer_cast<OptimizingPlanner>(registry.create("ST", setup->getSpaceInformation()));
    ASSERT_TRUE(planner);
    planner->setWarmStart(true);
    ASSERT_EQ(solveFrom(*setup, *planner, {0.0, 5.0}, {0.0, 0.0}, 0.0), ob::PlannerStatus::EXACT_SOLUTION);
    const og::PathGeometric first = solutionOf(*setup);
    const auto *b = first.getState(1)->as<stplan::spaces::StateTimeSpace::StateType>();
    // The same query again (an OMPL benchmark's repeated run): its start time is the trajectory's own start.
    ASSERT_EQ(solveFrom(*setup, *planner, {0.0, 5.0}, {0.0, 0.0}, 0.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_FALSE(planner->getLastWarmStarted());
    // A start 1 cm off the trajectory.
    ASSERT_EQ(solveFrom(*setup, *planner, b->position() + Eigen::Vector2d(0.0, 0.01), {0.0, 0.0}, b->time()),
              ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_FALSE(planner->getLastWarmStarted());
    // Continuing the trajectory it has now warm-starts; an obstacle that then stands on the rest of it makes the
    // front end's new path the input again.
    using State = stplan::spaces::StateTimeSpace::StateType;
    const og::PathGeometric second = solutionOf(*setup);
    const auto *c = second.getState(1)->as<State>();
    ASSERT_EQ(solveFrom(*setup, *planner, c->position(), {0.0, 0.0}, c->time()), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(planner->getLastWarmStarted());
    const og::PathGeometric third = solutionOf(*setup);
    const auto *d = third.getState(1)->as<State>();
    const auto *later = third.getState(third.getStateCount() / 2)->as<State>();
    setup->setObstacles(
        world::MovingObstacles({movingDisc(1, {4.0, 8.0}, {0.0, -1.0}), movingDisc(2, later->position(), {0.0, 0.0})}));
    const auto status = solveFrom(*setup, *planner, d->position(), {0.0, 0.0}, d->time());
    EXPECT_NE(status, ob::PlannerStatus::ABORT);
    EXPECT_FALSE(planner->getLastWarmStarted());
    EXPECT_EQ(planner->getWarmStartCount(), 1u);
    // Turning it off forgets the trajectory.
    planner->setWarmStart(false);
    EXPECT_FALSE(planner->getWarmStart());
}
