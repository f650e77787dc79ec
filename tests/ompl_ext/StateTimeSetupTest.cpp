#include <gtest/gtest.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <memory>
#include <string>

#include "common/PlannerFixtures.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/ompl_ext/ValidatedPlanner.h"
#include "stplan/planners/reference/StraightLinePlanner.h"
#include "stplan/planners/wrappers/OptimizingPlanner.h"

using namespace stplan::ext;
using namespace stplan::world;
using namespace stplan::test;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
std::shared_ptr<StateTimeSetup> freeSquare(bool validatePlanners = true)
{
    StateTimeSetup::Options options;
    options.validatePlanners = validatePlanners;
    auto setup = std::make_shared<StateTimeSetup>(WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}),
                                                  RobotLimits{1.8, 0.3}, options);
    setup->setQuery({1.0, 5.0}, {0.0, 0.0}, 0.0, {6.0, 5.0});
    return setup;
}

/** Whether a segment of the setup's solution path fails the exact motion validator. */
bool solutionHasAnInvalidSegment(const StateTimeSetup &setup)
{
    return setup.getProblemDefinition()->hasSolution() && !everySegmentValid(setup);
}
}  // namespace

TEST(StateTimeSetup, PutsAnOmplPlannerInsideTheGuardAtSetup)
{
    auto setup = freeSquare();
    const auto rrt = std::make_shared<og::RRT>(setup->getSpaceInformation());
    setup->setPlanner(rrt);
    EXPECT_EQ(setup->getPlanner(), rrt);  // until setup()
    setup->setup();
    const auto *guard = dynamic_cast<const ValidatedPlanner *>(setup->getPlanner().get());
    ASSERT_NE(guard, nullptr);
    EXPECT_EQ(guard->getInnerPlanner(), rrt);
    EXPECT_EQ(guard->getName(), "RRT");
    EXPECT_TRUE(guard->isSetup());
    setup->setup();  // once
    EXPECT_EQ(dynamic_cast<const ValidatedPlanner *>(setup->getPlanner().get())->getInnerPlanner(), rrt);
}

TEST(StateTimeSetup, GuardsThePlannerOfAnAllocatorAndOmplsDefaultPlanner)
{
    auto setup = freeSquare();
    setup->setPlannerAllocator([](const ob::SpaceInformationPtr &si) { return std::make_shared<og::BiEST>(si); });
    setup->setup();
    const auto *guard = dynamic_cast<const ValidatedPlanner *>(setup->getPlanner().get());
    ASSERT_NE(guard, nullptr);
    EXPECT_NE(dynamic_cast<const og::BiEST *>(guard->getInnerPlanner().get()), nullptr);

    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);  // "No planner specified. Using default."
    auto defaulted = freeSquare();
    defaulted->setup();
    EXPECT_NE(dynamic_cast<const ValidatedPlanner *>(defaulted->getPlanner().get()), nullptr);
}

TEST(StateTimeSetup, LeavesPlannersThatCheckTheirOwnPathsAndTheOptOutAlone)
{
    auto setup = freeSquare();
    const auto &si = setup->getSpaceInformation();
    const auto straight = std::make_shared<stplan::planners::StraightLinePlanner>(si);
    setup->setPlanner(straight);
    setup->setup();
    EXPECT_EQ(setup->getPlanner(), straight);

    const auto guard = std::make_shared<ValidatedPlanner>(si, std::make_shared<og::RRT>(si));
    setup->setPlanner(guard);
    setup->setup();
    EXPECT_EQ(setup->getPlanner(), guard);  // not wrapped twice

    // X+TESDF falls back to X's path, so it guards an X that does not check its paths itself.
    const auto optimizing =
        std::make_shared<stplan::planners::OptimizingPlanner>(si, std::make_shared<og::RRT>(si), "RRT+TESDF");
    EXPECT_NE(dynamic_cast<const ValidatedPlanner *>(optimizing->getInnerPlanner().get()), nullptr);
    setup->setPlanner(optimizing);
    setup->setup();
    EXPECT_EQ(setup->getPlanner(), optimizing);

    auto unguarded = freeSquare(false);
    const auto rrt = std::make_shared<og::RRT>(unguarded->getSpaceInformation());
    unguarded->setPlanner(rrt);
    unguarded->setup();
    EXPECT_EQ(unguarded->getPlanner(), rrt);
}

// BKPIECE1 and BiEST check their goal trees away from the goal, the opposite of the path's direction, so without a
// guard they report solutions that run back in time; StateTimeSetup's guard returns none. The same queries without
// the guard show that OMPL's planners still produce them.
TEST(StateTimeSetup, OmplPlannersReturnNoPathBackInTime)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    const auto planners = {"BKPIECE1", "BiEST"};
    for (const std::string name : planners)
    {
        int invalidGuarded = 0;
        int invalidUnguarded = 0;
        int solvedGuarded = 0;
        for (const bool guarded : {true, false})
        {
            ompl::RNG::setSeed(11);
            for (int query = 0; query < 10; ++query)
            {
                auto setup = freeSquare(guarded);
                const auto &si = setup->getSpaceInformation();
                ob::PlannerPtr planner;
                if (name == "BKPIECE1")
                    planner = std::make_shared<og::BKPIECE1>(si);
                else
                    planner = std::make_shared<og::BiEST>(si);
                setup->setPlanner(planner);
                ob::IterationTerminationCondition iterations(10000);
                const auto status = setup->solve(iterations);
                const bool invalid = solutionHasAnInvalidSegment(*setup);
                (guarded ? invalidGuarded : invalidUnguarded) += invalid ? 1 : 0;
                solvedGuarded += guarded && status == ob::PlannerStatus::EXACT_SOLUTION ? 1 : 0;
            }
        }
        EXPECT_EQ(invalidGuarded, 0) << name;
        EXPECT_GT(invalidUnguarded, 0) << name << ": the unguarded planner no longer shows the defect";
        RecordProperty(name + "_guarded_exact", solvedGuarded);
    }
}
