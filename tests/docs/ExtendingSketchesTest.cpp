// The sketches of docs/EXTENDING.md, run: they are built from the guide itself (tests/docs/CMakeLists.txt), so
// what a reader copies from it compiles against the real headers and does what the guide says it does.
#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "common/PlannerFixtures.h"
#include "factors/AccelerationLimitFactor.h"
#include "stplan/planners/reference/DelayedStraightPlanner.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/planners/reactive/SideStepPlanner.h"
#include "stplan/scenarios/CsvTrackReader.h"
#include "stplan/world/Exception.h"

namespace stplan::planners
{
void addDelayedStraight(PlannerRegistry &registry);  // the registration of EXTENDING.md 1.4
}

namespace
{
namespace ob = ompl::base;
using stplan::world::MovingObstacles;

// 1.4: the registration line gives the planner and, through addOptimizedVariants(), its +TESDF variant; 1.2 and
// 1.3: both planners answer a query whose every segment passes the exact motion validator.
TEST(ExtendingSketches, RegisteredPlannersSolveWithValidSegments)
{
    stplan::planners::PlannerRegistry registry;
    stplan::planners::addDelayedStraight(registry);
    registry.add(
        "SideStep",
        [](const ob::SpaceInformationPtr &si) { return std::make_shared<stplan::planners::SideStepPlanner>(si); },
        "heads for the goal, turns aside when that is predicted to collide");
    registry.addOptimizedVariants();
    for (const char *name : {"DelayedStraight", "DelayedStraight+TESDF", "SideStep"})
    {
        auto setup =
            stplan::test::makeSquareSetup(MovingObstacles({stplan::test::movingDisc(1, {5.0, 2.0}, {0.0, 1.0})}));
        setup->setPlanner(registry.create(name, setup->getSpaceInformation()));
        setup->setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
        const ob::PlannerStatus status = setup->solve(1.0);
        EXPECT_TRUE(status == ob::PlannerStatus::EXACT_SOLUTION || status == ob::PlannerStatus::APPROXIMATE_SOLUTION)
            << name << ": " << status.asString();
        if (setup->haveSolutionPath())
        {
            EXPECT_TRUE(stplan::test::everySegmentValid(*setup)) << name;
        }
    }
}

// 2.1: the reader reads the format it documents and names the line of an error.
TEST(ExtendingSketches, CsvTrackReaderReadsTracksAndNamesTheBadLine)
{
    const std::string good = ::testing::TempDir() + "extending_tracks.csv";
    std::ofstream(good) << "time,id,x,y\n0,1,0,0\n0,2,10,10\n40,1,10,0\n40,2,0,10\n";
    const stplan::scenarios::CsvTrackReader reader({});
    const auto scenario = reader.read(good);
    EXPECT_EQ(scenario.world.groundTruth().size(), 2u);
    EXPECT_DOUBLE_EQ(scenario.start.x(), 0.0);
    EXPECT_DOUBLE_EQ(scenario.goal.x(), 10.0);
    EXPECT_DOUBLE_EQ(scenario.trialTimeEnd, 10.0);

    const std::string bad = ::testing::TempDir() + "extending_bad.csv";
    std::ofstream(bad) << "time,id,x,y\n0,1,0,0\n0,1,1,1\n";
    try
    {
        reader.read(bad);
        ADD_FAILURE() << "accepted a time that does not follow the previous line";
    }
    catch (const stplan::world::InputError &e)
    {
        EXPECT_NE(std::string(e.what()).find(bad + ":3: "), std::string::npos) << e.what();
    }
}

// 3.1: the acceleration hinge is zero within the limit and grows beyond it.
TEST(ExtendingSketches, AccelerationLimitFactorIsAHinge)
{
    const std::unique_ptr<ceres::CostFunction> cost(
        stplan::optimization::AccelerationLimitFactor::create(0.1, 3.0, 0.05));
    const double previous[2] = {0.0, 0.0};
    const double within[2] = {0.2, -0.2};  // 2 m/s^2
    const double beyond[2] = {0.5, 0.0};   // 5 m/s^2 on x
    double residuals[2];
    const double *parameters[2] = {previous, within};
    ASSERT_TRUE(cost->Evaluate(parameters, residuals, nullptr));
    EXPECT_DOUBLE_EQ(residuals[0], 0.0);
    EXPECT_DOUBLE_EQ(residuals[1], 0.0);
    parameters[1] = beyond;
    ASSERT_TRUE(cost->Evaluate(parameters, residuals, nullptr));
    EXPECT_NEAR(residuals[0], (5.0 - 3.0) / 0.05, 1e-9);
    EXPECT_DOUBLE_EQ(residuals[1], 0.0);
}
}  // namespace
