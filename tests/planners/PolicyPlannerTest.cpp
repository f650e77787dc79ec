// The base of the reactive planners: a subclass that is a policy and nothing else plans through it (the query, the
// roll-out, the solution, PlannerData, control_period).
#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "common/PlannerFixtures.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/planners/reactive/PolicyPlanner.h"
#include "stplan/world/Exception.h"

using stplan::planners::PolicyPlanner;
using stplan::spaces::StateTimeSpace;
namespace ext = stplan::ext;
namespace world = stplan::world;
namespace ob = ompl::base;

namespace
{
/** The smallest policy planner: straight for the goal at a fixed speed, slowing down so as not to overshoot. */
class GoalSeekingPlanner : public PolicyPlanner
{
public:
    GoalSeekingPlanner(const ob::SpaceInformationPtr &si, double speed)
        : PolicyPlanner(si, "GoalSeeking"), speed_(speed)
    {
    }

    /** \brief How many policies the base asked for. */
    int policiesMade() const { return policiesMade_; }

protected:
    Policy makePolicy(const stplan::planners::PlanningQuery &query) override
    {
        ++policiesMade_;
        const Eigen::Vector2d goal = query.goal->getGoalPosition();
        const double speed = speed_;
        return [goal, speed](const Eigen::Vector2d &p, double, double duration) -> Eigen::Vector2d
        {
            const Eigen::Vector2d toGoal = goal - p;
            const double distance = toGoal.norm();
            return distance > 0.0 ? Eigen::Vector2d(toGoal / distance * std::min(speed, distance / duration))
                                  : Eigen::Vector2d::Zero();
        };
    }

private:
    double speed_;
    int policiesMade_{0};
};

/** The 10 m x 10 m square (time window 5 s after the start), the query from (1, 5) at t = 2 s to (6, 5). */
class PolicyPlannerTest : public ::testing::Test
{
protected:
    PolicyPlannerTest() { setup_->setQuery({1.0, 5.0}, {0.0, 0.0}, 2.0, {6.0, 5.0}); }

    std::shared_ptr<GoalSeekingPlanner> use(double speed)
    {
        auto planner = std::make_shared<GoalSeekingPlanner>(setup_->getSpaceInformation(), speed);
        setup_->setPlanner(planner);
        return planner;
    }

    const ompl::geometric::PathGeometric &solution() const { return setup_->getSolutionPath(); }

    const StateTimeSpace::StateType &lastState() const
    {
        return *solution().getState(solution().getStateCount() - 1)->as<StateTimeSpace::StateType>();
    }

    std::shared_ptr<ext::StateTimeSetup> setup_ = stplan::test::makeSquareSetup(world::MovingObstacles());
};
}  // namespace

TEST_F(PolicyPlannerTest, APolicyAloneSolvesExactlyThroughTheBase)
{
    const auto planner = use(1.5);
    ASSERT_EQ(setup_->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_EQ(planner->policiesMade(), 1);
    EXPECT_TRUE(setup_->getProblemDefinition()->hasExactSolution());
    EXPECT_LT((lastState().position() - Eigen::Vector2d(6.0, 5.0)).norm(), 0.3);
    // One waypoint per control period (0.1 s by default) at 1.5 m/s from t = 2 s.
    const std::size_t n = solution().getStateCount();
    ASSERT_EQ(n, 33u);  // 0.15 m per period: after 32 periods the robot is 0.2 m from the goal
    for (std::size_t i = 0; i < n; ++i)
        EXPECT_NEAR(solution().getState(i)->as<StateTimeSpace::StateType>()->time(), 2.0 + 0.1 * i, 1e-9) << i;
    EXPECT_TRUE(stplan::test::everySegmentValid(*setup_));
    // The base keeps its own roll-out; the problem's solution is a copy of it.
    ASSERT_NE(planner->getLastRollout(), nullptr);
    EXPECT_EQ(planner->getLastRollout()->getStateCount(), n);
    EXPECT_NE(static_cast<const void *>(planner->getLastRollout()), static_cast<const void *>(&solution()));
}

TEST_F(PolicyPlannerTest, IsApproximateWhenTheRollOutIsBlockedOrRunsOutOfTime)
{
    setup_->setObstacles(world::MovingObstacles({stplan::test::movingDisc(1, {4.0, 5.0}, {0.0, 0.0}, 0.5)}));
    use(1.5);
    ASSERT_EQ(setup_->solve(1.0), ob::PlannerStatus::APPROXIMATE_SOLUTION);
    EXPECT_TRUE(setup_->getProblemDefinition()->hasApproximateSolution());
    EXPECT_LT(lastState().x(), 4.0 - 0.5);  // stopped before the obstacle
    EXPECT_NEAR(setup_->getProblemDefinition()->getSolutionDifference(),
                (lastState().position() - Eigen::Vector2d(6.0, 5.0)).norm(), 1e-12);

    setup_->setObstacles(world::MovingObstacles());
    setup_->setQuery({1.0, 5.0}, {0.0, 0.0}, 2.0, {6.0, 5.0});
    use(0.5);  // 2.5 m in the 5 s window
    ASSERT_EQ(setup_->solve(1.0), ob::PlannerStatus::APPROXIMATE_SOLUTION);
    EXPECT_NEAR(lastState().time(), 7.0, 1e-9);
    EXPECT_NEAR(lastState().x(), 3.5, 1e-9);
    EXPECT_NEAR(setup_->getProblemDefinition()->getSolutionDifference(), 2.5, 1e-9);
}

TEST_F(PolicyPlannerTest, FillsPlannerDataWithTheRollOutAndClearForgetsIt)
{
    const auto planner = use(1.5);
    ASSERT_EQ(setup_->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    const unsigned int n = static_cast<unsigned int>(solution().getStateCount());
    ob::PlannerData data(setup_->getSpaceInformation());
    planner->getPlannerData(data);
    EXPECT_EQ(data.numVertices(), n);
    EXPECT_EQ(data.numEdges(), n - 1);
    EXPECT_EQ(data.numStartVertices(), 1u);
    EXPECT_EQ(data.numGoalVertices(), 1u);

    planner->clear();
    EXPECT_EQ(planner->getLastRollout(), nullptr);
    ob::PlannerData cleared(setup_->getSpaceInformation());
    planner->getPlannerData(cleared);
    EXPECT_EQ(cleared.numVertices(), 0u);
}

TEST_F(PolicyPlannerTest, DeclaresAndValidatesTheControlPeriod)
{
    const auto planner = use(1.5);
    EXPECT_TRUE(planner->getSpecs().approximateSolutions);
    EXPECT_TRUE(planner->getSpecs().directed);
    EXPECT_DOUBLE_EQ(planner->getControlPeriod(), 0.1);
    ASSERT_TRUE(planner->params().hasParam("control_period"));
    EXPECT_EQ(planner->params()["control_period"].getRangeSuggestion(), "0.01:0.01:1.0");
    EXPECT_TRUE(planner->params().setParam("control_period", "0.25"));
    EXPECT_DOUBLE_EQ(planner->getControlPeriod(), 0.25);
    for (const double bad : {0.0, -0.1, 1e-12, 0.009, 1.5, std::numeric_limits<double>::quiet_NaN()})
    {
        try
        {
            planner->setControlPeriod(bad);
            ADD_FAILURE() << bad << " accepted";
        }
        catch (const stplan::world::Exception &e)
        {
            EXPECT_STREQ(e.what(), "GoalSeeking: control_period must be in [0.01, 1] s");
        }
    }
    EXPECT_THROW(planner->params().setParam("control_period", "2"), stplan::world::Exception);
    EXPECT_DOUBLE_EQ(planner->getControlPeriod(), 0.25);  // a rejected value changes nothing

    ASSERT_EQ(setup_->solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
    for (std::size_t i = 0; i + 1 < solution().getStateCount(); ++i)
        EXPECT_NEAR(solution().getState(i + 1)->as<StateTimeSpace::StateType>()->time() -
                        solution().getState(i)->as<StateTimeSpace::StateType>()->time(),
                    0.25, 1e-9);
}

TEST_F(PolicyPlannerTest, NeedsAStateTimeSpaceAndAStateTimeValidityChecker)
{
    auto plane = std::make_shared<ob::RealVectorStateSpace>(2);
    plane->setBounds(0.0, 1.0);
    try
    {
        GoalSeekingPlanner planner(std::make_shared<ob::SpaceInformation>(plane), 1.0);
        ADD_FAILURE() << "a plain plane was accepted";
    }
    catch (const stplan::world::Exception &e)
    {
        EXPECT_STREQ(e.what(), "GoalSeeking: the state space must be a stplan::spaces::StateTimeSpace");
    }

    const auto planner = use(1.5);
    setup_->getSpaceInformation()->setStateValidityChecker(
        std::make_shared<ob::AllValidStateValidityChecker>(setup_->getSpaceInformation()));
    EXPECT_EQ(setup_->solve(1.0), ob::PlannerStatus::CRASH);
    EXPECT_EQ(planner->policiesMade(), 0);
}
