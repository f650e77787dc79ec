#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>

#include "common/PlannerFixtures.h"
#include "common/RandomObstacles.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/planners/reference/StraightLinePlanner.h"
#include "stplan/world/Exception.h"

using namespace stplan::ext;
using namespace stplan::world;
using namespace stplan::test;
using stplan::planners::StraightLinePlanner;
using stplan::spaces::StateTimeSpace;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
std::shared_ptr<StateTimeSetup> makeSetup(const MovingObstacles &obstacles)
{
    return withPlanner<StraightLinePlanner>(makeSquareSetup(obstacles));
}
}  // namespace

TEST(StraightLinePlanner, ExactSolutionInAnEmptyWorldTakesTheShortestTime)
{
    auto setup = makeSetup(MovingObstacles());
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 2.0, {9.0, 8.0});
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    const og::PathGeometric &path = setup->getSolutionPath();
    ASSERT_EQ(path.getStateCount(), 2u);
    const auto *end = path.getState(1)->as<StateTimeSpace::StateType>();
    EXPECT_NEAR(end->time(), 2.0 + 9.0 / 1.8, 1e-12);  // vMax on the longer axis
    EXPECT_NEAR(end->x(), 9.0, 1e-12);
    EXPECT_TRUE(path.check());
}

TEST(StraightLinePlanner, BlockedLineFailsWithoutAPath)
{
    auto setup = makeSetup(MovingObstacles({movingDisc(1, {5.0, 5.0}, {0.0, 0.0})}));
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    EXPECT_EQ(setup->solve(1.0), ob::PlannerStatus::ABORT);
    EXPECT_FALSE(setup->haveSolutionPath());
    ob::PlannerData data(setup->getSpaceInformation());
    setup->getPlannerData(data);
    EXPECT_EQ(data.numVertices(), 2u);  // the rejected motion is still reported as explored
    EXPECT_EQ(data.numGoalVertices(), 0u);
}

TEST(StraightLinePlanner, EveryReturnedPathPassesTheExactValidator)
{
    std::mt19937_64 engine(11);
    std::uniform_real_distribution<double> position(0.0, 10.0);
    int exact = 0;
    int failed = 0;
    for (int query = 0; query < 300; ++query)
    {
        auto setup = makeSetup(stplan::test::randomObstacles(engine, 10, 0.3));
        const Eigen::Vector2d start(position(engine), position(engine));
        setup->setQuery(start, {0.0, 0.0}, 0.0, {position(engine), position(engine)});
        if (!setup->getSpaceInformation()->isValid(setup->getProblemDefinition()->getStartState(0)))
            continue;
        const auto status = setup->solve(1.0);
        if (status != ob::PlannerStatus::EXACT_SOLUTION)
        {
            ++failed;
            EXPECT_FALSE(setup->haveSolutionPath());
            continue;
        }
        ++exact;
        ASSERT_TRUE(everySegmentValid(*setup));
    }
    EXPECT_GT(exact, 20);
    EXPECT_GT(failed, 20);
}

TEST(StraightLinePlanner, ParametersAreSetByName)
{
    auto setup = makeSetup(MovingObstacles());
    auto planner = setup->getPlanner();
    EXPECT_TRUE(planner->params().setParam("speed_fraction", "0.5"));
    EXPECT_DOUBLE_EQ(planner->as<StraightLinePlanner>()->getSpeedFraction(), 0.5);
    EXPECT_THROW(planner->params().setParam("speed_fraction", "1.5"),
                 stplan::world::Exception);                                  // rejected, not clamped
    EXPECT_ANY_THROW(planner->params().setParam("speed_fraction", "fast"));  // OMPL 1.5.2 throws on a bad cast
    EXPECT_DOUBLE_EQ(planner->as<StraightLinePlanner>()->getSpeedFraction(), 0.5);
    setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {9.0, 5.0});
    ASSERT_EQ(setup->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_NEAR(setup->getSolutionPath().getState(1)->as<StateTimeSpace::StateType>()->time(), 10.0, 1e-12);
}

TEST(PlannerRegistry, CreatesByNameAndRejectsUnknownNames)
{
    const auto registry = stplan::planners::PlannerRegistry::withDefaults();
    auto setup = makeSetup(MovingObstacles());
    EXPECT_TRUE(registry.contains("Straight"));
    EXPECT_EQ(registry.create("Straight", setup->getSpaceInformation())->getName(), "Straight");
    try
    {
        registry.create("NoSuchPlanner", setup->getSpaceInformation());
        FAIL() << "expected an world::UnknownNameError";
    }
    catch (const stplan::world::UnknownNameError &e)
    {
        EXPECT_EQ(e.kind(), "planner");
        EXPECT_EQ(e.name(), "NoSuchPlanner");
        EXPECT_EQ(e.known().rfind("Straight, ST-FE, WG, VO, DC, ", 0), 0u) << e.known();
        EXPECT_EQ(std::string(e.what()), "unknown planner 'NoSuchPlanner' (known: " + e.known() + ")");
    }
}
