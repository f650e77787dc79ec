#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "common/PlannerFixtures.h"
#include "stplan/ompl_ext/ArrivalTimeObjective.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/ompl_ext/ValidatedPlanner.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/planners/wrappers/OmplPlanners.h"
#include "stplan/world/Exception.h"

using namespace stplan::ext;
using namespace stplan::world;
using namespace stplan::test;
using stplan::ext::ValidatedPlanner;
using stplan::planners::OmplPlanners;
using stplan::planners::PlannerRegistry;
using stplan::spaces::StateTimeSpace;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
std::shared_ptr<StateTimeSetup> makeSetup()
{
    auto setup = makeSquareSetup(MovingObstacles());
    setup->setQuery({1.0, 5.0}, {0.0, 0.0}, 0.0, {4.0, 5.0});
    return setup;
}

/** A planner that reports a path whose second segment goes back in time, as PRM's undirected roadmap can. */
class BackwardPlanner : public ob::Planner
{
public:
    explicit BackwardPlanner(const ob::SpaceInformationPtr &si) : ob::Planner(si, "Backward")
    {
        declareParam<double>("knob", this, &BackwardPlanner::setKnob, &BackwardPlanner::getKnob, "0.:1.:10.");
    }
    ob::PlannerStatus solve(const ob::PlannerTerminationCondition & /*ptc*/) override
    {
        checkValidity();
        auto path = std::make_shared<og::PathGeometric>(si_, pis_.nextStart());
        ob::State *state = si_->allocState();
        const auto add = [&](double x, double t)
        {
            state->as<StateTimeSpace::StateType>()->set({x, 5.0}, {1.5, 1.5}, t);  // a random sampled velocity
            path->append(state);
        };
        add(2.0, 1.0);
        add(3.0, 0.5);  // back in time
        add(4.0, 2.0);
        si_->freeState(state);
        pdef_->addSolutionPath(path, false, 0.0, getName());
        return ob::PlannerStatus::EXACT_SOLUTION;
    }
    void setKnob(double knob) { knob_ = knob; }
    double getKnob() const { return knob_; }

private:
    double knob_{0.0};
};
/** A planner that returns no solution but explored: start -> a -> b (b back in time), start -> c. */
class ExplorerPlanner : public ob::Planner
{
public:
    explicit ExplorerPlanner(const ob::SpaceInformationPtr &si) : ob::Planner(si, "Explorer") {}
    ~ExplorerPlanner() override
    {
        for (auto *state : states_)
            si_->freeState(state);
    }
    ob::PlannerStatus solve(const ob::PlannerTerminationCondition & /*ptc*/) override
    {
        checkValidity();
        states_.push_back(si_->cloneState(pis_.nextStart()));
        const auto add = [&](double x, double y, double t)
        {
            states_.push_back(si_->allocState());
            states_.back()->as<StateTimeSpace::StateType>()->set({x, y}, {0.0, 0.0}, t);
        };
        add(2.0, 5.0, 1.0);  // a: 1 m in 1 s
        add(3.9, 5.0, 0.5);  // b: nearest the goal, but back in time from a
        add(2.5, 5.5, 1.0);  // c: 1.58 m from the goal
        return ob::PlannerStatus::TIMEOUT;
    }
    void getPlannerData(ob::PlannerData &data) const override
    {
        data.addStartVertex(ob::PlannerDataVertex(states_[0]));
        data.addEdge(ob::PlannerDataVertex(states_[0]), ob::PlannerDataVertex(states_[1]));
        data.addEdge(ob::PlannerDataVertex(states_[1]), ob::PlannerDataVertex(states_[2]));
        data.addEdge(ob::PlannerDataVertex(states_[0]), ob::PlannerDataVertex(states_[3]));
    }

private:
    std::vector<ob::State *> states_;
};
}  // namespace

TEST(OmplPlanners, RegistersEveryRequiredPlannerByItsOmplName)
{
    const auto registry = PlannerRegistry::withDefaults();
    auto setup = makeSetup();
    for (const std::string name : {"RRT", "RRTConnect", "RRTstar", "InformedRRTstar", "BITstar", "KPIECE1", "BKPIECE1",
                                   "EST", "BiEST", "SBL", "PRM", "LazyPRM", "FMT"})
    {
        ASSERT_TRUE(registry.contains(name)) << name;
        const auto planner = registry.create(name, setup->getSpaceInformation());
        EXPECT_EQ(planner->getName(), name);
        EXPECT_NE(dynamic_cast<ValidatedPlanner *>(planner.get()), nullptr) << name;
    }
}

TEST(OmplPlanners, ListsTheCaveatOfEveryPlannerUnsuitedToForwardOnlyTime)
{
    const auto registry = PlannerRegistry::withDefaults();
    for (const auto &entry : OmplPlanners::entries())
    {
        const bool unsuited = entry.name == "PRM" || entry.name == "LazyPRM" || entry.name == "BKPIECE1" ||
                              entry.name == "BiEST" || entry.name == "SBL";
        EXPECT_EQ(!entry.caveat.empty(), unsuited) << entry.name;
        EXPECT_EQ(registry.description(entry.name).find("unsuited") != std::string::npos, unsuited) << entry.name;
    }
}

TEST(OmplPlanners, ParametersReachTheOmplPlanner)
{
    const auto registry = PlannerRegistry::withDefaults();
    auto setup = makeSetup();
    const auto planner = registry.create("RRT", setup->getSpaceInformation());
    ASSERT_TRUE(planner->params().hasParam("range"));
    EXPECT_TRUE(planner->params().setParam("range", "0.75"));
    const auto &inner = planner->as<ValidatedPlanner>()->getInnerPlanner();
    EXPECT_DOUBLE_EQ(inner->as<og::RRT>()->getRange(), 0.75);
    EXPECT_TRUE(planner->params().setParam("goal_bias", "0.2"));
    EXPECT_DOUBLE_EQ(inner->as<og::RRT>()->getGoalBias(), 0.2);
}

TEST(OmplPlanners, RRTstarArrivesWithTheArrivalTimeObjective)
{
    ompl::RNG::setSeed(3);
    auto setup = makeSetup();
    const auto registry = PlannerRegistry::withDefaults();
    const auto planner = registry.create("RRTstar", setup->getSpaceInformation());
    planner->setProblemDefinition(setup->getProblemDefinition());
    const auto status = planner->solve(ob::timedPlannerTerminationCondition(0.3));
    const auto pdef = setup->getProblemDefinition();
    ASSERT_TRUE(pdef->hasOptimizationObjective());
    EXPECT_NE(dynamic_cast<const ArrivalTimeObjective *>(pdef->getOptimizationObjective().get()), nullptr);
    ASSERT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
    const auto *path = pdef->getSolutionPath()->as<og::PathGeometric>();
    const auto *end = path->getState(path->getStateCount() - 1)->as<StateTimeSpace::StateType>();
    // The cost of the path is its arrival time, and it cannot beat the straight line at vMax.
    EXPECT_NEAR(path->cost(pdef->getOptimizationObjective()).value(), end->time(), 1e-9);
    EXPECT_GE(end->time(), (3.0 - 0.3) / 1.8 - 1e-9);
    for (std::size_t i = 0; i + 1 < path->getStateCount(); ++i)
    {
        ASSERT_TRUE(setup->getSpaceInformation()->checkMotion(path->getState(i), path->getState(i + 1)));
        // Every state carries the velocity of the motion that leaves it.
        const auto *a = path->getState(i)->as<StateTimeSpace::StateType>();
        const auto *b = path->getState(i + 1)->as<StateTimeSpace::StateType>();
        const Eigen::Vector2d v = (b->position() - a->position()) / (b->time() - a->time());
        EXPECT_NEAR((a->velocity() - v).norm(), 0.0, 1e-9);
    }
}

TEST(ValidatedPlanner, CutsSolutionsAtTheFirstSegmentBackInTime)
{
    auto setup = makeSetup();
    const auto si = setup->getSpaceInformation();
    auto planner = std::make_shared<ValidatedPlanner>(si, std::make_shared<BackwardPlanner>(si));
    EXPECT_EQ(planner->getName(), "Backward");
    EXPECT_TRUE(planner->params().setParam("knob", "3"));  // the inner planner's parameters are its own
    planner->setProblemDefinition(setup->getProblemDefinition());
    EXPECT_EQ(planner->solve(ob::timedPlannerTerminationCondition(0.1)), ob::PlannerStatus::APPROXIMATE_SOLUTION);
    EXPECT_EQ(planner->getTruncatedSegments(), 2u);
    const auto pdef = setup->getProblemDefinition();
    ASSERT_TRUE(pdef->hasSolution());
    EXPECT_TRUE(pdef->hasApproximateSolution());
    const auto *path = pdef->getSolutionPath()->as<og::PathGeometric>();
    ASSERT_EQ(path->getStateCount(), 2u);
    EXPECT_TRUE(si->checkMotion(path->getState(0), path->getState(1)));
    EXPECT_NEAR(path->getState(0)->as<StateTimeSpace::StateType>()->vx(), 1.0, 1e-12);  // (2 - 1) m / 1 s
    EXPECT_NEAR(pdef->getSolutionDifference(), 2.0, 1e-9);                              // 2 m short of (4, 5)
    ob::PlannerData data(si);
    planner->getPlannerData(data);
    EXPECT_EQ(data.properties["truncated_segments INTEGER"], "2");
}

TEST(ValidatedPlanner, RejectsAnInnerPlannerOnAnotherSpaceInformation)
{
    auto a = makeSetup();
    auto b = makeSetup();
    EXPECT_THROW(ValidatedPlanner(a->getSpaceInformation(), std::make_shared<og::RRT>(b->getSpaceInformation())),
                 stplan::world::Exception);
}

TEST(ValidatedPlanner, FallsBackToTheBestValidBranchOfTheExploration)
{
    auto setup = makeSetup();
    const auto si = setup->getSpaceInformation();
    auto planner = std::make_shared<ValidatedPlanner>(si, std::make_shared<ExplorerPlanner>(si));
    planner->setProblemDefinition(setup->getProblemDefinition());
    EXPECT_EQ(planner->solve(ob::timedPlannerTerminationCondition(0.1)), ob::PlannerStatus::APPROXIMATE_SOLUTION);
    const auto pdef = setup->getProblemDefinition();
    ASSERT_TRUE(pdef->hasSolution());
    const auto *path = pdef->getSolutionPath()->as<og::PathGeometric>();
    ASSERT_EQ(path->getStateCount(), 2u);  // start -> c: b is nearer but only reachable back in time
    EXPECT_NEAR(path->getState(1)->as<StateTimeSpace::StateType>()->x(), 2.5, 1e-12);
    EXPECT_TRUE(si->checkMotion(path->getState(0), path->getState(1)));
}

// BIT* as registered finds the direct path and returns within its time limit: with the goal region's unbounded
// sample count it would never leave its setup, and with an exact heuristic it would prune its own solution and then
// never return from its informed sampler.
TEST(OmplPlanners, BITstarReturnsAfterFindingTheDirectPath)
{
    auto setup = makeSetup();
    const auto planner = PlannerRegistry::withDefaults().create("BITstar", setup->getSpaceInformation());
    planner->setProblemDefinition(setup->getProblemDefinition());
    EXPECT_EQ(planner->solve(ob::timedPlannerTerminationCondition(0.3)), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(planner->getName(), "BITstar");  // not renamed to kBITstar
    const auto *path = setup->getProblemDefinition()->getSolutionPath()->as<og::PathGeometric>();
    EXPECT_TRUE(everySegmentValid(*setup, *path));
}

// OMPL's Benchmark reads progress properties from a thread of its own; BIT*'s vertex and sample counts walk
// containers that BIT* rebuilds while it prunes, so `stplan bench` would crash on them: they are hidden.
TEST(OmplPlanners, BITstarHidesTheProgressPropertiesThatRaceWithPruning)
{
    auto setup = makeSetup();
    const auto planner = PlannerRegistry::withDefaults().create("BITstar", setup->getSpaceInformation());
    const auto &properties = planner->getPlannerProgressProperties();
    EXPECT_EQ(properties.count("current free states INTEGER"), 0u);
    EXPECT_EQ(properties.count("current graph vertices INTEGER"), 0u);
    EXPECT_EQ(properties.count("best cost DOUBLE"), 1u);  // the progress plot's cost curve stays
    EXPECT_EQ(properties.count("state collision checks INTEGER"), 1u);

    ValidatedPlanner rrt(setup->getSpaceInformation(), std::make_shared<og::RRT>(setup->getSpaceInformation()));
    EXPECT_THROW(rrt.hideProgressProperties({"no such property INTEGER"}), stplan::world::Exception);
}

// OMPL 1.5.2's FMT dereferences a missing (or stale, after clear()) goal state when no valid goal state can be
// sampled; the registered FMT returns without an exact solution instead, after a clear() as in the closed loop.
TEST(OmplPlanners, FMTSurvivesAGoalItCannotSample)
{
    const ObstacleTrack parked = movingDisc(1, {4.0, 5.0}, {0.0, 0.0});
    auto setup = makeSetup();
    const auto planner = PlannerRegistry::withDefaults().create("FMT", setup->getSpaceInformation());
    // First a goal it can sample (FMT keeps that goal state), then, after clear() as in the closed loop, one it
    // cannot (an obstacle parked on it): the kept state was freed by clear().
    for (const bool blocked : {false, true})
    {
        if (blocked)
            setup->setObstacles(MovingObstacles({parked}));
        planner->clear();
        setup->getProblemDefinition()->clearSolutionPaths();
        planner->setProblemDefinition(setup->getProblemDefinition());
        const auto status = planner->solve(ob::timedPlannerTerminationCondition(0.2));
        EXPECT_TRUE(!blocked || status != ob::PlannerStatus::EXACT_SOLUTION);
        const auto pdef = setup->getProblemDefinition();
        if (pdef->hasSolution())
        {
            EXPECT_TRUE(everySegmentValid(*setup, *pdef->getSolutionPath()->as<og::PathGeometric>()));
        }
    }
}
