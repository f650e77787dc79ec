// The contract every registered planner must keep: whatever it returns, every segment passes the exact motion
// validator. Planners are taken from PlannerRegistry::withDefaults(), so planners registered later are covered.

#include <gtest/gtest.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cctype>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "stplan/ompl_ext/StateTimeGoalRegion.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/ConstantVelocityPredictor.h"

using stplan::spaces::StateTimeSpace;
namespace ext = stplan::ext;
namespace world = stplan::world;
namespace scenarios = stplan::scenarios;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
/** A planning query: a scenario snapshot with a random start (clear), start velocity and goal. */
struct Query
{
    const scenarios::Scenario *scenario;
    double time;
    Eigen::Vector2d start;
    Eigen::Vector2d velocity;
    Eigen::Vector2d goal;
};

const std::vector<scenarios::Scenario> &scenarios()
{
    static const std::vector<scenarios::Scenario> loaded = []
    {
        const scenarios::ScenarioCatalog catalog(STPLAN_DATA_DIR);
        return std::vector<scenarios::Scenario>{catalog.load("sim"), catalog.load("students003")};
    }();
    return loaded;
}

Eigen::Vector2d randomInside(std::mt19937_64 &engine, const world::WorkspaceBoundary &boundary)
{
    const Eigen::Vector2d lower = boundary.lowerCorner();
    const Eigen::Vector2d upper = boundary.upperCorner();
    std::uniform_real_distribution<double> x(lower.x(), upper.x());
    std::uniform_real_distribution<double> y(lower.y(), upper.y());
    for (;;)
    {
        const Eigen::Vector2d p(x(engine), y(engine));
        if (boundary.signedDistance(p) > 0.05)
            return p;
    }
}

/** 25 queries on each scenario, from fixed seeds: half from the scenario's own start to its goal, half between
    random points, with random start velocities. */
std::vector<Query> queries()
{
    std::vector<Query> result;
    std::mt19937_64 engine(20240605);
    for (const auto &scenario : scenarios())
    {
        std::uniform_real_distribution<double> time(scenario.trialTimeBegin, scenario.trialTimeEnd);
        std::uniform_real_distribution<double> speed(-scenario.limits.vMax, scenario.limits.vMax);
        const auto &truth = scenario.world.groundTruth();
        for (int i = 0; i < 25; ++i)
        {
            Query query{&scenario, 0.0, scenario.start, Eigen::Vector2d::Zero(), scenario.goal};
            if (i % 2 == 1)
            {
                query.start = randomInside(engine, scenario.world.boundary());
                query.goal = randomInside(engine, scenario.world.boundary());
                query.velocity = Eigen::Vector2d(speed(engine), speed(engine));
            }
            do
                query.time = time(engine);
            while (truth.clearance(query.start, query.time) < 0.05);
            result.push_back(query);
        }
    }
    return result;
}

class AllPlanners : public testing::TestWithParam<std::string>
{
};

TEST_P(AllPlanners, EveryReturnedSegmentPassesTheExactMotionValidator)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(7);
    const auto registry = stplan::planners::PlannerRegistry::withDefaults();
    const world::ConstantVelocityPredictor predictor;
    int answered = 0;
    int exact = 0;
    int invalidSegments = 0;
    int checkedSegments = 0;
    for (const Query &query : queries())
    {
        const scenarios::Scenario &scenario = *query.scenario;
        ext::StateTimeSetup setup(scenario.world.boundary(), scenario.limits);
        setup.getEnvironment()->setStaticObstacles(scenario.world.staticObstacles());
        setup.setObstacles(predictor.predict(scenario.world.observe(query.time, 0.1)));
        setup.setQuery(query.start, query.velocity, query.time, query.goal);
        const auto si = setup.getSpaceInformation();
        const ob::PlannerPtr planner = registry.create(GetParam(), si);
        planner->setProblemDefinition(setup.getProblemDefinition());
        // Sampling planners use the whole budget; 0.05 s keeps the suite short.
        const ob::PlannerStatus status = planner->solve(ob::timedPlannerTerminationCondition(0.05));
        const auto pdef = setup.getProblemDefinition();
        if (!pdef->hasSolution())
        {
            EXPECT_NE(status, ob::PlannerStatus::EXACT_SOLUTION);
            continue;
        }
        ++answered;
        const auto *path = pdef->getSolutionPath()->as<og::PathGeometric>();
        ASSERT_GE(path->getStateCount(), 1u);
        const auto *first = path->getState(0)->as<StateTimeSpace::StateType>();
        EXPECT_NEAR(first->time(), query.time, 1e-9) << GetParam() << ": the path must start at the query's time";
        EXPECT_NEAR((first->position() - query.start).norm(), 0.0, 1e-9) << GetParam();
        for (std::size_t i = 0; i + 1 < path->getStateCount(); ++i)
        {
            ++checkedSegments;
            if (!si->checkMotion(path->getState(i), path->getState(i + 1)))
                ++invalidSegments;
        }
        if (status == ob::PlannerStatus::EXACT_SOLUTION && !pdef->hasApproximateSolution())
        {
            ++exact;
            EXPECT_TRUE(pdef->getGoal()->isSatisfied(path->getState(path->getStateCount() - 1)))
                << GetParam() << ": an exact solution must end in the goal region";
        }
    }
    EXPECT_EQ(invalidSegments, 0) << GetParam() << ": " << invalidSegments << " of " << checkedSegments
                                  << " returned segments are rejected by the exact motion validator";
    RecordProperty("answered", answered);
    RecordProperty("exact", exact);
    RecordProperty("segments", checkedSegments);
}

std::string testName(const testing::TestParamInfo<std::string> &info)
{
    std::string name = info.param;
    for (char &c : name)
        if (!std::isalnum(static_cast<unsigned char>(c)))
            c = '_';
    return name;
}

INSTANTIATE_TEST_SUITE_P(Registry, AllPlanners,
                         testing::ValuesIn(stplan::planners::PlannerRegistry::withDefaults().names()), testName);
}  // namespace
