#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/benchmark/Benchmark.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "common/InputErrors.h"
#include "common/PlannerFixtures.h"
#include "common/RandomObstacles.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/planners/frontend/StateTimeAStar.h"
#include "stplan/planners/reference/StraightLinePlanner.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/scenarios/YamlScenarioReader.h"
#include "stplan/world/ConstantVelocityPredictor.h"
#include "stplan/world/Exception.h"

using namespace stplan::ext;
using namespace stplan::world;
using namespace stplan::test;
using stplan::planners::StateTimeAStar;
using stplan::scenarios::Scenario;
using stplan::scenarios::ScenarioCatalog;
using stplan::scenarios::YamlScenarioReader;
using stplan::spaces::StateTimeSpace;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
const std::string RESOURCES = STPLAN_TEST_RESOURCES_DIR;

std::shared_ptr<StateTimeSetup> makeSetup(const WorkspaceBoundary &boundary, const RobotLimits &limits,
                                          const MovingObstacles &obstacles)
{
    return withPlanner<StateTimeAStar>(makeStateTimeSetup(boundary, limits, obstacles));
}

std::shared_ptr<StateTimeSetup> squareSetup(const MovingObstacles &obstacles)
{
    return withPlanner<StateTimeAStar>(makeSquareSetup(obstacles));
}

const StateTimeSpace::StateType *stateAt(const og::PathGeometric &path, std::size_t i)
{
    return path.getState(i)->as<StateTimeSpace::StateType>();
}

/** The path's position at time t (piecewise linear). */
Eigen::Vector2d positionAt(const og::PathGeometric &path, double t)
{
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
    {
        const auto *a = stateAt(path, i);
        const auto *b = stateAt(path, i + 1);
        if (t <= b->time())
            return a->position() + (t - a->time()) / (b->time() - a->time()) * (b->position() - a->position());
    }
    return stateAt(path, path.getStateCount() - 1)->position();
}

/** The first time the path reaches x (piecewise linear), or NaN. */
double timeAtX(const og::PathGeometric &path, double x)
{
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
    {
        const auto *a = stateAt(path, i);
        const auto *b = stateAt(path, i + 1);
        if ((a->x() - x) * (b->x() - x) <= 0.0 && a->x() != b->x())
            return a->time() + (x - a->x()) / (b->x() - a->x()) * (b->time() - a->time());
    }
    return std::nan("");
}
}  // namespace

TEST(StateTimeAStar, RandomQueriesGiveOnlyValidSegments)
{
    const ScenarioCatalog catalog(STPLAN_DATA_DIR);
    const ConstantVelocityPredictor predictor;
    std::mt19937_64 engine(99);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int queries = 0;
    int exact = 0;
    for (const std::string name : {"sim", "students001", "students003", "crowds_zara01", "biwi_eth"})
    {
        const Scenario scenario = catalog.load(name);
        const auto setup = makeSetup(scenario.world.boundary(), scenario.limits, MovingObstacles());
        const auto &boundary = scenario.world.boundary();
        for (int q = 0; q < 220;)
        {
            const double t = scenario.trialTimeBegin + unit(engine) * (scenario.trialTimeEnd - scenario.trialTimeBegin);
            // Half the queries between the scenario's start and goal, half between random points.
            Eigen::Vector2d start = scenario.start;
            Eigen::Vector2d goal = scenario.goal;
            if (q % 2 == 1)
            {
                const Eigen::Vector2d lo = boundary.lowerCorner();
                const Eigen::Vector2d hi = boundary.upperCorner();
                start = lo + (hi - lo).cwiseProduct(Eigen::Vector2d(unit(engine), unit(engine)));
                goal = lo + (hi - lo).cwiseProduct(Eigen::Vector2d(unit(engine), unit(engine)));
                if (!boundary.contains(start) || !boundary.contains(goal))
                    continue;
            }
            setup->setObstacles(predictor.predict(scenario.world.observe(t)));
            setup->setQuery(start, {0.0, 0.0}, t, goal);
            if (!setup->getSpaceInformation()->isValid(setup->getProblemDefinition()->getStartState(0)))
                continue;
            ++q;
            ++queries;
            const auto status = setup->solve(ob::timedPlannerTerminationCondition(1.0));
            ASSERT_TRUE(status == ob::PlannerStatus::EXACT_SOLUTION ||
                        status == ob::PlannerStatus::APPROXIMATE_SOLUTION)
                << name << " query " << q << ": " << status.asString();
            const og::PathGeometric &path = setup->getSolutionPath();
            ASSERT_TRUE(everySegmentValid(*setup, path)) << name << " query " << q;
            EXPECT_EQ(stateAt(path, 0)->position(), start);
            EXPECT_DOUBLE_EQ(stateAt(path, 0)->time(), t);
            if (status == ob::PlannerStatus::EXACT_SOLUTION)
            {
                ++exact;
                EXPECT_NEAR((stateAt(path, path.getStateCount() - 1)->position() - goal).norm(), 0.0, 1e-9);
            }
        }
    }
    EXPECT_GE(queries, 1000);
    // Most queries are solved outright; the rest are partial paths towards the goal.
    EXPECT_GT(exact, queries / 2);
    RecordProperty("queries", queries);
    RecordProperty("exact", exact);
}

TEST(StateTimeAStar, FindsTheMovingGapInAWall)
{
    const Scenario scenario = YamlScenarioReader().read(RESOURCES + "/moving_gap.yaml");
    const auto setup = makeSetup(scenario.world.boundary(), scenario.limits, scenario.world.groundTruth());
    setup->setQuery(scenario.start, {0.0, 0.0}, 0.0, scenario.goal);
    // The straight line is blocked by the wall.
    auto straight = std::make_shared<stplan::planners::StraightLinePlanner>(setup->getSpaceInformation());
    straight->setProblemDefinition(setup->getProblemDefinition());
    EXPECT_EQ(straight->solve(ob::timedPlannerTerminationCondition(1.0)), ob::PlannerStatus::ABORT);

    for (const char *mode : {"navi_gate", "navi_distance", "time"})
    {
        setup->getPlanner()->params().setParam("cost_mode", mode);
        setup->getProblemDefinition()->clearSolutionPaths();
        ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION) << mode;
        const og::PathGeometric &path = setup->getSolutionPath();
        EXPECT_TRUE(everySegmentValid(*setup, path)) << mode;
        // The wall is crossed inside the gap, whose centre is at y = 2.75 + t.
        const double crossing = timeAtX(path, 5.0);
        ASSERT_TRUE(std::isfinite(crossing)) << mode;
        EXPECT_LT(std::abs(positionAt(path, crossing).y() - (2.75 + crossing)), 0.45) << mode;
    }
}

TEST(StateTimeAStar, WaitsForAnObstacleThatBlocksTheCorridor)
{
    const Scenario scenario = YamlScenarioReader().read(RESOURCES + "/must_wait.yaml");
    const auto setup = makeSetup(scenario.world.boundary(), scenario.limits, scenario.world.groundTruth());
    setup->setQuery(scenario.start, {0.0, 0.0}, 0.0, scenario.goal);
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    const og::PathGeometric &path = setup->getSolutionPath();
    EXPECT_TRUE(everySegmentValid(*setup, path));
    // The disc closes the corridor at x = 3 until 4.5 s: the robot passes x = 3 only after that.
    EXPECT_GT(timeAtX(path, 3.0), 4.0);
    // So it arrives well after the 5.6 s of the straight line (PlaceNode prefers moving to resting, so the
    // waiting may be done by pacing to and fro behind the disc).
    EXPECT_GT(stateAt(path, path.getStateCount() - 1)->time(), 4.5 + 7.0 / 1.8);
    EXPECT_NEAR((stateAt(path, path.getStateCount() - 1)->position() - scenario.goal).norm(), 0.0, 1e-9);
}

TEST(StateTimeAStar, HandlesFewAndDegenerateObstacles)
{
    const auto still = [](int id, double x, double y) { return movingDisc(id, {x, y}, {0.0, 0.0}); };
    const std::vector<MovingObstacles> worlds = {
        MovingObstacles(),                                          // none
        MovingObstacles({still(0, 5.0, 5.0)}),                      // one, on the line
        MovingObstacles({still(0, 5.0, 5.0), still(1, 7.0, 5.0)}),  // two
        MovingObstacles({still(0, 2.0, 5.5), still(1, 4.0, 5.5), still(2, 6.0, 5.5), still(3, 8.0, 5.5)}),  // collinear
        MovingObstacles({still(0, 5.0, 5.0), still(1, 5.0, 5.0)}),  // coincident
        MovingObstacles({still(0, 1.0, 4.0), still(1, 1.0, 6.0)}),  // the start on their Delaunay edge
    };
    const std::vector<Eigen::Vector2d> starts = {{0.0, 5.0}, {0.0, 5.0}, {0.0, 5.0},
                                                 {0.0, 5.0}, {0.0, 5.0}, {1.0, 5.0}};
    for (std::size_t w = 0; w < worlds.size(); ++w)
    {
        const auto setup = squareSetup(worlds[w]);
        setup->setQuery(starts[w], {0.0, 0.0}, 0.0, {10.0, 5.0});
        ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION) << "world " << w;
        EXPECT_TRUE(everySegmentValid(*setup, setup->getSolutionPath())) << "world " << w;
    }
}

TEST(StateTimeAStar, GoalOccupiedGivesAValidPartialPath)
{
    const auto setup = squareSetup(MovingObstacles({movingDisc(0, {10.0, 5.0}, {0.0, 0.0})}));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::APPROXIMATE_SOLUTION);
    const og::PathGeometric &path = setup->getSolutionPath();
    EXPECT_TRUE(everySegmentValid(*setup, path));
    // It gets as near as the safe distance allows.
    EXPECT_LT((stateAt(path, path.getStateCount() - 1)->position() - Eigen::Vector2d(10.0, 5.0)).norm(), 1.5);
}

TEST(StateTimeAStar, GoalCrossedByAnObstacleIsReachedAfterIt)
{
    // An obstacle walks through the goal; the robot arrives once it has gone.
    const auto setup = squareSetup(MovingObstacles({movingDisc(0, {9.0, 0.0}, {0.0, 1.0})}));
    setup->setQuery({6.0, 5.0}, {0.0, 0.0}, 0.0, {9.0, 5.0});
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(everySegmentValid(*setup, setup->getSolutionPath()));
}

TEST(StateTimeAStar, StartInCollisionIsInvalidStart)
{
    const auto setup = squareSetup(MovingObstacles({movingDisc(0, {0.1, 5.0}, {0.0, 0.0})}));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    EXPECT_EQ(setup->solve(1.0), ob::PlannerStatus::INVALID_START);
}

TEST(StateTimeAStar, AFiredTerminationConditionStopsTheSearch)
{
    std::mt19937_64 engine(5);
    const auto setup = squareSetup(stplan::test::randomObstacles(engine, 30, 0.3));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    if (!setup->getSpaceInformation()->isValid(setup->getProblemDefinition()->getStartState(0)))
        GTEST_SKIP() << "start in collision for this seed";
    setup->setup();
    const auto status = setup->getPlanner()->solve(ob::PlannerTerminationCondition([] { return true; }));
    // Nothing was expanded: the answer is the start alone, as a partial solution.
    EXPECT_EQ(status, ob::PlannerStatus::APPROXIMATE_SOLUTION);
    EXPECT_EQ(setup->getPlanner()->as<StateTimeAStar>()->getNodeCount(), 1u);
}

TEST(StateTimeAStar, ParametersPlannerDataAndClear)
{
    const auto setup = squareSetup(MovingObstacles());
    auto planner = setup->getPlanner();
    auto &params = planner->params();
    for (const char *name :
         {"time_step", "horizon", "headings", "durations", "max_duration", "cost_mode", "allow_wait"})
        EXPECT_TRUE(params.hasParam(name)) << name;
    EXPECT_TRUE(params.setParam("cost_mode", "time"));
    EXPECT_EQ(planner->as<StateTimeAStar>()->getCostModeValue(), StateTimeAStar::CostMode::TIME);
    EXPECT_TRUE(params.setParam("headings", "32"));
    EXPECT_EQ(planner->as<StateTimeAStar>()->getHeadings(), 32);
    EXPECT_THROW(params.setParam("cost_mode", "fastest"), stplan::world::Exception);
    EXPECT_THROW(params.setParam("headings", "2"), stplan::world::Exception);

    setup->setObstacles(MovingObstacles({movingDisc(0, {5.0, 5.0}, {0.0, 0.0})}));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    ob::PlannerData data(setup->getSpaceInformation());
    setup->getPlannerData(data);
    EXPECT_GE(data.numVertices(), 2u);
    EXPECT_EQ(data.numStartVertices(), 1u);
    EXPECT_EQ(data.numGoalVertices(), 1u);
    EXPECT_EQ(data.numEdges(), data.numVertices() - 1);  // a search tree
    planner->clear();
    EXPECT_EQ(planner->as<StateTimeAStar>()->getNodeCount(), 0u);
}

TEST(StateTimeAStar, HorizonAndSliceCountAreBounded)
{
    const auto setup = squareSetup(MovingObstacles());
    auto &params = setup->getPlanner()->params();
    EXPECT_NE(exceptionOf([&] { params.setParam("horizon", "3601"); }).find("horizon must be in (0, 3600] s"),
              std::string::npos);
    EXPECT_NE(exceptionOf([&] { params.setParam("horizon", "2.1e8"); }).find("horizon"), std::string::npos);
    // 3600 s at 0.01 s would be 360000 slices: whichever of the two is set last is refused.
    ASSERT_TRUE(params.setParam("time_step", "0.01"));
    EXPECT_NE(exceptionOf([&] { params.setParam("horizon", "3600"); }).find("horizon must be at most 100000"),
              std::string::npos);
    ASSERT_TRUE(params.setParam("horizon", "1000"));
    EXPECT_NE(exceptionOf([&] { params.setParam("time_step", "0.005"); }).find("time_step"), std::string::npos);
    EXPECT_EQ(setup->getPlanner()->as<StateTimeAStar>()->getHorizon(), 1000.0);
    EXPECT_EQ(setup->getPlanner()->as<StateTimeAStar>()->getTimeStep(), 0.01);
}

TEST(StateTimeAStar, TheLongestHorizonStopsByTheTerminationCondition)
{
    std::mt19937_64 engine(5);
    const auto setup = squareSetup(stplan::test::randomObstacles(engine, 30, 0.3));
    auto &params = setup->getPlanner()->params();
    ASSERT_TRUE(params.setParam("time_step", "0.04"));
    ASSERT_TRUE(params.setParam("horizon", "3600"));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    if (!setup->getSpaceInformation()->isValid(setup->getProblemDefinition()->getStartState(0)))
        GTEST_SKIP() << "start in collision for this seed";
    setup->setup();
    // 90001 slices are allocated; a termination condition that fires after a few checks ends the search.
    int checks = 0;
    const auto status = setup->getPlanner()->solve(ob::PlannerTerminationCondition([&] { return ++checks > 50; }));
    EXPECT_TRUE(status == ob::PlannerStatus::APPROXIMATE_SOLUTION || status == ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_GE(setup->getPlanner()->as<StateTimeAStar>()->getNodeCount(), 1u);
}

TEST(StateTimeAStar, RunsUnderOmplBenchmark)
{
    std::mt19937_64 engine(8);
    auto setup = squareSetup(stplan::test::randomObstacles(engine, 20, 0.3));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    ompl::tools::Benchmark benchmark(*setup, "st-fe");
    benchmark.addPlanner(std::make_shared<StateTimeAStar>(setup->getSpaceInformation()));
    ompl::tools::Benchmark::Request request(1.0, 1000.0, 3, 0.05, false, false, false);
    benchmark.benchmark(request);
    const auto &experiment = benchmark.getRecordedExperimentData();
    ASSERT_EQ(experiment.planners.size(), 1u);
    EXPECT_EQ(experiment.planners[0].name, "geometric_ST-FE");
    EXPECT_EQ(experiment.planners[0].runs.size(), 3u);
    EXPECT_EQ(experiment.planners[0].runs[0].at("solved BOOLEAN"), "1");
}

TEST(StateTimeAStar, IsRegisteredAsStFe)
{
    const auto registry = stplan::planners::PlannerRegistry::withDefaults();
    const auto setup = squareSetup(MovingObstacles());
    EXPECT_EQ(registry.create("ST-FE", setup->getSpaceInformation())->getName(), "ST-FE");
}

namespace
{
/** ST-FE on the square among obstacles, from start to goal (both at rest at t = 0), with the given parameters. */
std::shared_ptr<StateTimeSetup> solvedWith(const MovingObstacles &obstacles, const Eigen::Vector2d &start,
                                           const Eigen::Vector2d &goal,
                                           const std::vector<std::pair<std::string, std::string>> &parameters,
                                           ob::PlannerStatus *status)
{
    auto setup = squareSetup(obstacles);
    for (const auto &[name, value] : parameters)
        EXPECT_TRUE(setup->getPlanner()->params().setParam(name, value)) << name << " = " << value;
    setup->setQuery(start, {0.0, 0.0}, 0.0, goal);
    *status = setup->solve(5.0);
    return setup;
}

/** The fraction of the first segment's length that brings the path closer to the goal. */
double firstSegmentProgress(const og::PathGeometric &path, const Eigen::Vector2d &goal)
{
    const Eigen::Vector2d a = stateAt(path, 0)->position();
    const Eigen::Vector2d b = stateAt(path, 1)->position();
    return ((goal - a).norm() - (goal - b).norm()) / (b - a).norm();
}
}  // namespace

// The paper's placement score adds a unitless cosine to the metres moved in any direction, so from the
// start the diagonal (sqrt(2) vMax) beats the straight motion towards the goal; the progress score ranks motions by
// the distance to the goal they gain.
TEST(StateTimeAStar, ProgressPlacementLeavesTheStartEdgeTowardsTheGoal)
{
    // A disc that crosses the straight line where the robot would be at full speed, so the search must expand.
    const MovingObstacles obstacles({movingDisc(1, {6.0, 9.0}, {0.0, -1.2}, 0.5)});
    const Eigen::Vector2d start(0.0, 5.0);
    const Eigen::Vector2d goal(10.0, 5.0);
    ob::PlannerStatus status;
    const auto progress = solvedWith(obstacles, start, goal, {{"placement_score", "progress"}}, &status);
    ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(everySegmentValid(*progress));
    EXPECT_GT(firstSegmentProgress(progress->getSolutionPath(), goal), 0.95);

    const auto paper = solvedWith(obstacles, start, goal, {{"placement_score", "paper"}}, &status);
    ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_LT(firstSegmentProgress(paper->getSolutionPath(), goal), 0.8);  // the diagonal
    EXPECT_THROW(progress->getPlanner()->as<StateTimeAStar>()->setPlacementScore("cosine"), stplan::world::Exception);
}

// More than one speed per heading. With speeds = 2 the half-speed primitives are there and every segment
// stays within the per-axis limit.
TEST(StateTimeAStar, SlowerSpeedsAreOfferedAndStayWithinTheLimit)
{
    auto setup = squareSetup(MovingObstacles({movingDisc(1, {5.0, 5.0}, {0.0, 0.0}, 0.5)}));
    auto *planner = setup->getPlanner()->as<StateTimeAStar>();
    planner->setSpeeds(2);
    EXPECT_EQ(planner->getSpeeds(), 2);
    EXPECT_THROW(planner->setSpeeds(0), stplan::world::Exception);
    setup->setQuery({1.0, 5.0}, {0.0, 0.0}, 0.0, {9.0, 5.0});
    ASSERT_EQ(setup->solve(5.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(everySegmentValid(*setup));
    const auto &path = setup->getSolutionPath();
    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
    {
        const Eigen::Vector2d step = stateAt(path, i + 1)->position() - stateAt(path, i)->position();
        EXPECT_LE(step.cwiseAbs().maxCoeff() / (stateAt(path, i + 1)->time() - stateAt(path, i)->time()),
                  1.8 * (1.0 + 1e-9));
    }
}

// With goal_reach = point, GoalReached needs a clear straight motion to the goal point itself; with goal_reach =
// disc, a point of the disc of half the tolerance around it is enough, so a goal point a parked obstacle grazes is
// still reached.
TEST(StateTimeAStar, GoalDiscIsReachedWhereTheGoalPointIsBlocked)
{
    const MovingObstacles obstacles({movingDisc(1, {9.2, 5.0}, {0.0, 0.0})});  // 0.2 m from the goal: inside it
    const Eigen::Vector2d goal(9.0, 5.0);
    ob::PlannerStatus status;
    const auto point = solvedWith(obstacles, {1.0, 5.0}, goal, {{"goal_reach", "point"}}, &status);
    EXPECT_EQ(status, ob::PlannerStatus::APPROXIMATE_SOLUTION);
    const auto disc = solvedWith(obstacles, {1.0, 5.0}, goal, {{"goal_reach", "disc"}}, &status);
    ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(everySegmentValid(*disc));
    const auto &path = disc->getSolutionPath();
    const Eigen::Vector2d end = stateAt(path, path.getStateCount() - 1)->position();
    EXPECT_LE((end - goal).norm(), 0.15 + 1e-9);
    EXPECT_TRUE(disc->getProblemDefinition()->getGoal()->isSatisfied(path.getState(path.getStateCount() - 1)));
}

// Under NaviCost a wait costs nothing, so with the progress score a search whose way a parked obstacle
// blocks drives up to it and fills the slices with free waits there until the horizon ends it with a partial path.
// A cost per second (time_weight) makes idling cost what it costs the robot, and the detour is found (under A*,
// heuristic_weight 1: a weighted search may leave the pocket greedily even without it).
TEST(StateTimeAStar, TimeWeightKeepsTheSearchFromIdlingInFrontOfAParkedObstacle)
{
    const MovingObstacles obstacles({movingDisc(1, {5.0, 5.0}, {0.0, 0.0}, 0.5)});
    const Eigen::Vector2d goal(10.0, 5.0);
    ob::PlannerStatus status;
    const auto idle =
        solvedWith(obstacles, {0.0, 5.0}, goal,
                   {{"placement_score", "progress"}, {"time_weight", "0"}, {"heuristic_weight", "1"}}, &status);
    EXPECT_EQ(status, ob::PlannerStatus::APPROXIMATE_SOLUTION);
    const auto weighted =
        solvedWith(obstacles, {0.0, 5.0}, goal,
                   {{"placement_score", "progress"}, {"time_weight", "1.8"}, {"heuristic_weight", "1"}}, &status);
    ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(everySegmentValid(*weighted));
    const auto &path = weighted->getSolutionPath();
    // No longer than the straight line at full speed plus a second.
    EXPECT_LT(stateAt(path, path.getStateCount() - 1)->time(), 10.0 / 1.8 + 1.0);
    EXPECT_THROW(weighted->getPlanner()->as<StateTimeAStar>()->setTimeWeight(-1.0), stplan::world::Exception);
}

namespace
{
/** Where the path crosses x (first crossing, piecewise linear): its y, or NaN. */
double yAtX(const og::PathGeometric &path, double x)
{
    const double t = timeAtX(path, x);
    return std::isnan(t) ? t : positionAt(path, t).y();
}
}  // namespace

// navi_gate compares a gate's centre-to-centre width with d0 = 2 C_s, which every passable gate exceeds, and the
// search ends at the first node with a clear line to the goal, whose last motion pays no gate at all: under it the
// front end has no preference for clearance. navi_clearance charges every motion, the last one included, by its
// exact least clearance, and ends when a complete path is the cheapest entry in OPEN.
TEST(StateTimeAStar, ClearanceCostPrefersTheWiderOfTwoPassableGates)
{
    // Three standing pedestrians in a column at x = 5 (C_s = 0.5 m), with a gate of free width 0.7 m on one side
    // of the middle one and of 1.9 m on the other. The robot's line y = 5 passes the middle one 0.1 m off centre,
    // on the narrow gate's side, so that side is the shorter way.
    for (const bool narrowBelow : {true, false})
    {
        const double middle = narrowBelow ? 5.1 : 4.9;
        const double below = narrowBelow ? middle - 1.7 : middle - 2.9;
        const double above = narrowBelow ? middle + 2.9 : middle + 1.7;
        const MovingObstacles obstacles({movingDisc(1, {5.0, below}, {0.0, 0.0}, 0.5),
                                         movingDisc(2, {5.0, middle}, {0.0, 0.0}, 0.5),
                                         movingDisc(3, {5.0, above}, {0.0, 0.0}, 0.5)});
        const Eigen::Vector2d start(2.0, 5.0);
        const Eigen::Vector2d goal(8.0, 5.0);
        // Which side of the middle pedestrian the path passes it on: +1 above, -1 below.
        const auto side = [&](const og::PathGeometric &path) { return yAtX(path, 5.0) > middle ? 1 : -1; };
        const int narrowSide = narrowBelow ? -1 : 1;
        ob::PlannerStatus status;
        // Both under A* (heuristic_weight 1): the preference is the cheapest path's, which a weighted search need
        // not find.
        const auto gate =
            solvedWith(obstacles, start, goal, {{"cost_mode", "navi_gate"}, {"heuristic_weight", "1"}}, &status);
        ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
        EXPECT_TRUE(everySegmentValid(*gate));
        // Below, the gate cost takes the narrow gate; in the mirror image the 16 headings happen to make the wide
        // side as short. The clearance cost takes the wide gate in both.
        if (narrowBelow)
        {
            EXPECT_EQ(side(gate->getSolutionPath()), narrowSide);
        }
        const auto clearance =
            solvedWith(obstacles, start, goal, {{"cost_mode", "navi_clearance"}, {"heuristic_weight", "1"}}, &status);
        ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
        EXPECT_TRUE(everySegmentValid(*clearance));
        EXPECT_EQ(side(clearance->getSolutionPath()), -narrowSide) << "narrow below: " << narrowBelow;
        // In the wide gate, well clear of both its pedestrians.
        const double y = yAtX(clearance->getSolutionPath(), 5.0);
        const double far = narrowBelow ? above : below;
        EXPECT_GT(std::min(std::abs(y - middle), std::abs(y - far)), 0.5 + 0.5);
    }
}

// A weighted heuristic (f = g + w h) makes the search greedier: on students003 snapshots the searches
// with w = 2 create fewer nodes than A*'s, every path they return is valid, and they still reach the goal.
TEST(StateTimeAStar, HeuristicWeightSearchesLessAndStaysValid)
{
    const ScenarioCatalog catalog(STPLAN_DATA_DIR);
    const ConstantVelocityPredictor predictor;
    const Scenario scenario = catalog.load("students003");
    std::mt19937_64 engine(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::size_t nodes[2] = {0, 0};
    int exact[2] = {0, 0};
    int queries = 0;
    const auto setup = makeSetup(scenario.world.boundary(), scenario.limits, MovingObstacles());
    auto *astar = setup->getPlanner()->as<StateTimeAStar>();
    while (queries < 60)
    {
        const double t = scenario.trialTimeBegin + unit(engine) * (scenario.trialTimeEnd - scenario.trialTimeBegin);
        setup->setObstacles(predictor.predict(scenario.world.observe(t)));
        setup->setQuery(scenario.start, {0.0, 0.0}, t, scenario.goal);
        if (!setup->getSpaceInformation()->isValid(setup->getProblemDefinition()->getStartState(0)))
            continue;
        ++queries;
        for (int k = 0; k < 2; ++k)
        {
            astar->setHeuristicWeight(k == 0 ? 1.0 : 2.0);
            setup->getPlanner()->clear();
            setup->getProblemDefinition()->clearSolutionPaths();
            const auto status = setup->solve(ob::timedPlannerTerminationCondition(1.0));
            ASSERT_TRUE(status == ob::PlannerStatus::EXACT_SOLUTION ||
                        status == ob::PlannerStatus::APPROXIMATE_SOLUTION);
            ASSERT_TRUE(everySegmentValid(*setup, setup->getSolutionPath())) << "w index " << k << " query " << queries;
            nodes[k] += astar->getNodeCount();
            exact[k] += status == ob::PlannerStatus::EXACT_SOLUTION ? 1 : 0;
        }
    }
    EXPECT_LT(nodes[1], nodes[0] * 8 / 10);
    EXPECT_GE(exact[1], exact[0] - 3);
    EXPECT_GT(exact[1], queries / 3);
    EXPECT_THROW(astar->setHeuristicWeight(0.9), stplan::world::Exception);
    EXPECT_THROW(astar->setHeuristicWeight(5.5), stplan::world::Exception);
    RecordProperty("nodes_a_star", static_cast<int>(nodes[0]));
    RecordProperty("nodes_weighted", static_cast<int>(nodes[1]));
}

TEST(StateTimeAStar, ReusingTheLastCallsSlicesChangesNothingButHowTheyAreBuilt)
{
    // Consecutive calls 0.1 s apart on the real sequences, as in the closed loop: with reuse_slices on, slices are
    // moved from the last call's (pedestrians matched by id, some arriving and leaving between calls); the paths
    // must be the same, state for state, as those of a planner that triangulates every slice itself.
    const ScenarioCatalog catalog(STPLAN_DATA_DIR);
    const ConstantVelocityPredictor predictor;
    int calls = 0;
    int freshWith = 0;
    int freshWithout = 0;
    for (const std::string name : {"students001", "students003", "crowds_zara01"})
    {
        const Scenario scenario = catalog.load(name);
        const auto reusing = makeSetup(scenario.world.boundary(), scenario.limits, MovingObstacles());
        const auto fresh = makeSetup(scenario.world.boundary(), scenario.limits, MovingObstacles());
        fresh->getPlanner()->params().setParam("reuse_slices", "0");
        ASSERT_TRUE(reusing->getPlanner()->as<StateTimeAStar>()->getReuseSlices());
        for (int k = 0; k < 60; ++k)
        {
            const double t = scenario.trialTimeBegin + 0.1 * k;
            for (const auto &setup : {reusing, fresh})
            {
                setup->setObstacles(predictor.predict(scenario.world.observe(t)));
                setup->setQuery(scenario.start, {0.0, 0.0}, t, scenario.goal);
            }
            if (!reusing->getSpaceInformation()->isValid(reusing->getProblemDefinition()->getStartState(0)))
                continue;
            const ob::PlannerStatus::StatusType status = reusing->solve(ob::timedPlannerTerminationCondition(10.0));
            ASSERT_EQ(status, ob::PlannerStatus::StatusType(fresh->solve(ob::timedPlannerTerminationCondition(10.0))));
            const og::PathGeometric &a = reusing->getSolutionPath();
            const og::PathGeometric &b = fresh->getSolutionPath();
            ASSERT_EQ(a.getStateCount(), b.getStateCount()) << name << " call " << k;
            for (std::size_t i = 0; i < a.getStateCount(); ++i)
            {
                ASSERT_EQ(stateAt(a, i)->position(), stateAt(b, i)->position()) << name << " call " << k;
                ASSERT_EQ(stateAt(a, i)->time(), stateAt(b, i)->time()) << name << " call " << k;
            }
            const auto *withReuse = reusing->getPlanner()->as<StateTimeAStar>();
            const auto *without = fresh->getPlanner()->as<StateTimeAStar>();
            EXPECT_EQ(withReuse->getBuiltSliceCount(), without->getBuiltSliceCount());
            freshWith += withReuse->getBuiltSliceCount() - withReuse->getMovedSliceCount();
            freshWithout += without->getBuiltSliceCount() - without->getMovedSliceCount();
            ++calls;
        }
    }
    EXPECT_GT(calls, 150);
    // Only a call's first slice, and slices far from any earlier one, are triangulated anew.
    EXPECT_LT(freshWith, freshWithout / 4);
    RecordProperty("fresh_triangulations_with_reuse", freshWith);
    RecordProperty("fresh_triangulations_without", freshWithout);
}
