#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "common/PlannerFixtures.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/planners/reference/SafeIntervalPlanner.h"
#include "stplan/planners/reference/SpaceTimeRRTstar.h"
#include "stplan/scenarios/YamlScenarioReader.h"
#include "stplan/world/Exception.h"

using namespace stplan::ext;
using namespace stplan::world;
using namespace stplan::test;
using stplan::planners::SafeIntervalPlanner;
using stplan::planners::SpaceTimeRRTstar;
using stplan::scenarios::Scenario;
using stplan::scenarios::YamlScenarioReader;
using stplan::spaces::StateTimeSpace;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
const std::string RESOURCES = STPLAN_TEST_RESOURCES_DIR;

/** A termination condition that ends after `iterations` checks: the planner checks once per sample, so the run
    does not depend on the machine's speed. */
ob::PlannerTerminationCondition afterIterations(int iterations)
{
    auto count = std::make_shared<int>(0);
    return ob::PlannerTerminationCondition([count, iterations] { return ++*count > iterations; });
}

}  // namespace

TEST(SpaceTimeRRTstar, CrossesTheMovingGapAndImprovesWithTime)
{
    ompl::RNG::setSeed(13);  // with a count of iterations as the budget, every run is the same run
    const Scenario scenario = YamlScenarioReader().read(RESOURCES + "/moving_gap.yaml");
    const auto setup = withPlanner<SpaceTimeRRTstar>(
        makeStateTimeSetup(scenario.world.boundary(), scenario.limits, scenario.world.groundTruth(), 10.0));
    setup->setQuery(scenario.start, {0.0, 0.0}, 0.0, scenario.goal);
    ASSERT_EQ(setup->solve(afterIterations(20000)), ob::PlannerStatus::EXACT_SOLUTION);
    const og::PathGeometric &path = setup->getSolutionPath();
    EXPECT_TRUE(everySegmentValid(*setup, path));
    EXPECT_NEAR(
        (path.getState(path.getStateCount() - 1)->as<StateTimeSpace::StateType>()->position() - scenario.goal).norm(),
        0.0, 1e-9);
    const auto *planner = setup->getPlanner()->as<SpaceTimeRRTstar>();
    // The first solution came early and later ones were earlier: the last is the path returned.
    EXPECT_GE(planner->getSolutionCount(), 2);
    EXPECT_LT(planner->getBestArrival(), planner->getFirstArrival());
    EXPECT_DOUBLE_EQ(arrivalOf(path), planner->getBestArrival());
    EXPECT_LT(planner->getFirstSolutionSeconds(), 1.0);
    // No path beats the free-space time (10 m at 1.8 m/s), and after 20000 samples it is within 15 % of SIPP's
    // earliest arrival on its lattice.
    EXPECT_GE(arrivalOf(path), 10.0 / 1.8 - 1e-9);
    const auto sipp = withPlanner<SafeIntervalPlanner>(
        makeStateTimeSetup(scenario.world.boundary(), scenario.limits, scenario.world.groundTruth(), 10.0));
    sipp->setQuery(scenario.start, {0.0, 0.0}, 0.0, scenario.goal);
    ASSERT_EQ(sipp->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_LE(arrivalOf(path), 1.15 * arrivalOf(sipp->getSolutionPath()));

    // The planner data holds both trees, with the goal states as goal vertices.
    ob::PlannerData data(setup->getSpaceInformation());
    setup->getPlanner()->getPlannerData(data);
    EXPECT_EQ(data.numStartVertices(), 1u);
    EXPECT_GE(data.numGoalVertices(), 1u);
    EXPECT_GT(data.numEdges(), 0u);
    EXPECT_EQ(data.properties.count("first_solution_time_s REAL"), 1u);
}

TEST(SpaceTimeRRTstar, AGoalHeldForEverGivesAnHonestApproximateSolution)
{
    ompl::RNG::setSeed(17);
    const auto setup = withPlanner<SpaceTimeRRTstar>(
        makeSquareSetup(MovingObstacles({movingDisc(0, {8.0, 5.0}, {0.0, 0.0}, 0.5)}), 10.0));
    setup->setQuery({1.0, 5.0}, {0.3, 0.0}, 0.0, {8.0, 5.0});
    ASSERT_EQ(setup->solve(afterIterations(5000)), ob::PlannerStatus::APPROXIMATE_SOLUTION);
    const auto pdef = setup->getProblemDefinition();
    EXPECT_TRUE(pdef->hasApproximateSolution());
    // Approximate, and says how far off: the disc keeps every path at least 0.5 m from the goal.
    EXPECT_GE(pdef->getSolutionDifference(), 0.5 - 1e-9);
    const og::PathGeometric &path = setup->getSolutionPath();
    EXPECT_TRUE(everySegmentValid(*setup, path));
    EXPECT_EQ(path.getState(0)->as<StateTimeSpace::StateType>()->velocity(), Eigen::Vector2d(0.3, 0.0));
    EXPECT_EQ(setup->getPlanner()->as<SpaceTimeRRTstar>()->getSolutionCount(), 0);
}

TEST(SpaceTimeRRTstar, ALongGreedyConnectStopsByTheTerminationCondition)
{
    // 1 km of free space at the smallest range: connecting the goal tree to a sample takes thousands of 5 cm steps.
    ompl::RNG::setSeed(19);
    const auto setup = withPlanner<SpaceTimeRRTstar>(makeStateTimeSetup(
        WorkspaceBoundary::rectangle({0.0, 0.0}, {1000.0, 1000.0}), RobotLimits{1.8, 0.3}, MovingObstacles(), 10.0));
    ASSERT_TRUE(setup->getPlanner()->params().setParam("range", "0.05"));
    setup->setQuery({10.0, 500.0}, {0.0, 0.0}, 0.0, {990.0, 500.0});
    // Ten looks at the condition: one per sample, and one every 64 steps of a connect.
    const auto status = setup->solve(afterIterations(10));
    EXPECT_TRUE(status == ob::PlannerStatus::APPROXIMATE_SOLUTION || status == ob::PlannerStatus::TIMEOUT)
        << status.asString();
    const std::size_t vertices = setup->getPlanner()->as<SpaceTimeRRTstar>()->getVertexCount();
    EXPECT_GT(vertices, 64u);  // the connect did run past one check
    EXPECT_LE(vertices, 10u * 64u + 16u);
}

TEST(SpaceTimeRRTstar, TheTimeBoundStopsGrowingAtTenMillionSeconds)
{
    // A goal held for ever, a new batch after every sample and the bound growing a hundredfold each time: without
    // a cap it is infinite after about 150 samples, and an extension towards a sample at an infinite time gets a
    // vertex at a NaN time.
    ompl::RNG::setSeed(23);
    const auto setup = withPlanner<SpaceTimeRRTstar>(
        makeSquareSetup(MovingObstacles({movingDisc(0, {8.0, 5.0}, {0.0, 0.0}, 0.5)}), 10.0));
    auto &params = setup->getPlanner()->params();
    ASSERT_TRUE(params.setParam("batch_size", "1"));
    ASSERT_TRUE(params.setParam("time_bound_factor", "100"));
    setup->setQuery({1.0, 5.0}, {0.0, 0.0}, 0.0, {8.0, 5.0});
    ASSERT_EQ(setup->solve(afterIterations(2000)), ob::PlannerStatus::APPROXIMATE_SOLUTION);
    EXPECT_TRUE(everySegmentValid(*setup, setup->getSolutionPath()));
    ob::PlannerData data(setup->getSpaceInformation());
    setup->getPlannerData(data);
    double latest = 0.0;
    for (unsigned int i = 0; i < data.numVertices(); ++i)
    {
        const double t = data.getVertex(i).getState()->as<StateTimeSpace::StateType>()->time();
        ASSERT_TRUE(std::isfinite(t)) << i;
        latest = std::max(latest, t);
    }
    EXPECT_LE(latest, 1e7);
}

TEST(SpaceTimeRRTstar, ParametersAreSetByNameAndCheckedAndTheRegistryKnowsIt)
{
    const auto setup = withPlanner<SpaceTimeRRTstar>(makeSquareSetup(MovingObstacles()));
    auto &params = setup->getPlanner()->params();
    const auto *planner = setup->getPlanner()->as<SpaceTimeRRTstar>();
    EXPECT_TRUE(params.setParam("range", "1.5"));
    EXPECT_DOUBLE_EQ(planner->getRange(), 1.5);
    EXPECT_TRUE(params.setParam("batch_size", "64"));
    EXPECT_EQ(planner->getBatchSize(), 64);
    EXPECT_THROW(params.setParam("range", "0"), stplan::world::Exception);
    EXPECT_THROW(params.setParam("time_bound_factor", "1"), stplan::world::Exception);
    EXPECT_THROW(params.setParam("initial_time_bound_factor", "0.5"), stplan::world::Exception);
    EXPECT_THROW(params.setParam("batch_size", "0"), stplan::world::Exception);
    const auto registry = stplan::planners::PlannerRegistry::withDefaults();
    EXPECT_EQ(registry.create("STRRTstar", setup->getSpaceInformation())->getName(), "STRRTstar");
    EXPECT_TRUE(registry.contains("STRRTstar+TESDF"));
}
