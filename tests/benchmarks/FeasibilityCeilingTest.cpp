#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "stplan/benchmarks/ClosedLoopRunner.h"
#include "stplan/benchmarks/FeasibilityCeiling.h"
#include "stplan/ompl_ext/StateTimeMotionValidator.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/scenarios/YamlScenarioReader.h"
#include "stplan/spaces/StateTimeSpace.h"

using namespace stplan;
using stplan::benchmarks::ClosedLoopRunner;
using stplan::benchmarks::EvalOptions;
using stplan::benchmarks::FeasibilityCeiling;

namespace
{
const std::string RESOURCES = STPLAN_TEST_RESOURCES_DIR;

/** Whether every segment of the witness passes a fresh exact motion validator against the scenario's truth. */
bool witnessValid(const scenarios::Scenario &scenario, const FeasibilityCeiling::Witness &witness)
{
    ext::StateTimeSetup setup(scenario.world.boundary(), scenario.limits);
    setup.setObstacles(scenario.world.groundTruth());
    setup.getEnvironment()->setStaticObstacles(scenario.world.staticObstacles());
    const auto si = setup.getSpaceInformation();
    ompl::base::State *a = si->allocState();
    ompl::base::State *b = si->allocState();
    bool valid = witness.waypoints.size() >= 2;
    for (std::size_t i = 0; valid && i + 1 < witness.waypoints.size(); ++i)
    {
        const Eigen::Vector3d &p = witness.waypoints[i];
        const Eigen::Vector3d &q = witness.waypoints[i + 1];
        const Eigen::Vector2d velocity = (q.head<2>() - p.head<2>()) / (q.z() - p.z());
        a->as<spaces::StateTimeSpace::StateType>()->set(p.head<2>(), velocity, p.z());
        b->as<spaces::StateTimeSpace::StateType>()->set(q.head<2>(), velocity, q.z());
        valid = si->checkMotion(a, b);
    }
    si->freeState(a);
    si->freeState(b);
    return valid;
}
}  // namespace

TEST(FeasibilityCeiling, FindsTheDoorThatOpensLaterAndItsWitnessIsValid)
{
    const scenarios::Scenario scenario = scenarios::YamlScenarioReader().read(RESOURCES + "/sipp_door.yaml");
    const EvalOptions options;
    const auto witness = FeasibilityCeiling(scenario, options).search(scenario.world, 0.0);
    ASSERT_TRUE(witness.feasible);
    EXPECT_TRUE(witnessValid(scenario, witness));
    const Eigen::Vector3d &end = witness.waypoints.back();
    EXPECT_LE((end.head<2>() - scenario.goal).norm(), options.goalTolerance + 1e-9);
    EXPECT_LE(end.z(), options.maxTime);
    // The door opens at 3 s: nothing reaches the goal disc before 3 s plus the run from the door.
    EXPECT_GT(end.z(), 3.0 + (4.0 - options.goalTolerance) / 1.8 - 0.05);
}

TEST(FeasibilityCeiling, AGoalTakenBeforeTheRobotCanGetThereIsNotFeasible)
{
    const scenarios::Scenario scenario = scenarios::YamlScenarioReader().read(RESOURCES + "/ceiling_goal_taken.yaml");
    const auto witness = FeasibilityCeiling(scenario, EvalOptions()).search(scenario.world, 0.0);
    EXPECT_FALSE(witness.feasible);
    EXPECT_TRUE(witness.waypoints.empty());
    // With a trial shorter than the robot needs, the open square is not feasible either; with enough time it is.
    const scenarios::Scenario open = scenarios::YamlScenarioReader().read(RESOURCES + "/sipp_door.yaml");
    EvalOptions shortTrial;
    shortTrial.maxTime = 4.0;
    EXPECT_FALSE(FeasibilityCeiling(open, shortTrial).search(open.world, 0.0).feasible);
}

TEST(FeasibilityCeiling, MatchesTheIndependentLatticeCheckOnStudents003)
{
#ifdef STPLAN_SANITIZE
    // Three whole-lattice searches of a crowded sequence take minutes under the sanitizers; the other tests take
    // the ceiling's code through them.
    GTEST_SKIP() << "Release only";
#endif
    // An independent lattice check (5 cm, 0.1 s) found students003's seed-1 trial 21 infeasible (two pedestrians
    // close the whole reachable area within 0.09 s) and its neighbours feasible.
    const scenarios::ScenarioCatalog catalog(STPLAN_DATA_DIR);
    const scenarios::Scenario scenario = catalog.load("students003");
    const auto registry = planners::PlannerRegistry::withDefaults();
    EvalOptions options;
    options.ceiling = true;
    const ClosedLoopRunner runner(scenario, registry, options);
    EXPECT_FALSE(runner.isFeasible(21, 1));
    EXPECT_TRUE(runner.isFeasible(20, 1));
    EXPECT_TRUE(runner.isFeasible(22, 1));
}
