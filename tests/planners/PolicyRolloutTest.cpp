// The roll-out of a velocity policy into a state-time path (planners/src/reactive/PolicyRollout.h, a private header):
// one segment per control period, cut at the end time, stopped before the first segment the motion validator rejects,
// exact when the goal is reached.
#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>

#include <cmath>
#include <limits>
#include <vector>

#include "common/PlannerFixtures.h"
#include "reactive/PolicyRollout.h"
#include "stplan/ompl_ext/StateTimeSetup.h"

using stplan::planners::detail::PolicyRollout;
using stplan::spaces::StateTimeSpace;
namespace ext = stplan::ext;
namespace world = stplan::world;
namespace ob = ompl::base;

namespace
{
/** One call of the policy, as the roll-out made it. */
struct PolicyCall
{
    Eigen::Vector2d position;
    double time;
    double duration;
};

/** The 10 m x 10 m square, a robot with vMax 1.8 m/s, one query from (1, 5) at t = 0 to (9, 5) (tolerance 0.3 m,
    time window [0, 5] s), and the policy's calls recorded. */
class PolicyRolloutTest : public ::testing::Test
{
protected:
    PolicyRolloutTest() { setup_->setQuery({1.0, 5.0}, {0.0, 0.0}, 0.0, {9.0, 5.0}); }

    /** A policy that records its calls and then answers with velocity(call index). */
    PolicyRollout::Policy recorded(std::function<Eigen::Vector2d(std::size_t)> velocity)
    {
        return [this, velocity](const Eigen::Vector2d &p, double t, double duration)
        {
            calls_.push_back({p, t, duration});
            return velocity(calls_.size() - 1);
        };
    }

    PolicyRollout::Result roll(const PolicyRollout::Policy &policy, double controlPeriod, double endTime,
                               const ob::PlannerTerminationCondition &ptc = ob::plannerNonTerminatingCondition())
    {
        const auto &pdef = setup_->getProblemDefinition();
        return PolicyRollout::run(setup_->getSpaceInformation(), pdef->getStartState(0),
                                  *pdef->getGoal()->as<ext::StateTimeGoalRegion>(), policy, controlPeriod, endTime,
                                  ptc);
    }

    static const StateTimeSpace::StateType &state(const PolicyRollout::Result &result, std::size_t i)
    {
        return *result.path->getState(i)->as<StateTimeSpace::StateType>();
    }

    std::shared_ptr<ext::StateTimeSetup> setup_ = stplan::test::makeSquareSetup(world::MovingObstacles());
    std::vector<PolicyCall> calls_;
};
}  // namespace

TEST_F(PolicyRolloutTest, SegmentsLastOneControlPeriodUntilTheGoalIsReached)
{
    const auto result = roll(recorded([](std::size_t) { return Eigen::Vector2d(1.8, 0.0); }), 0.25, 5.0);
    // 0.45 m per period: the 18th segment ends at x = 9.1, the first state within 0.3 m of the goal.
    ASSERT_EQ(result.path->getStateCount(), 19u);
    EXPECT_TRUE(result.exact);
    EXPECT_FALSE(result.truncated);
    EXPECT_NEAR(result.distanceToGoal, 0.1, 1e-9);
    ASSERT_EQ(calls_.size(), 18u);
    for (std::size_t i = 0; i < result.path->getStateCount(); ++i)
    {
        EXPECT_NEAR(state(result, i).time(), 0.25 * static_cast<double>(i), 1e-12) << i;
        EXPECT_NEAR(state(result, i).x(), 1.0 + 0.45 * static_cast<double>(i), 1e-9) << i;
        EXPECT_NEAR(state(result, i).y(), 5.0, 1e-12) << i;
        // Each state carries the velocity of the motion that leaves it; the last one that of the motion arriving.
        EXPECT_EQ(state(result, i).velocity(), Eigen::Vector2d(1.8, 0.0)) << i;
    }
    for (std::size_t k = 0; k < calls_.size(); ++k)
    {
        EXPECT_EQ(calls_[k].position, state(result, k).position()) << k;
        EXPECT_EQ(calls_[k].time, state(result, k).time()) << k;
        EXPECT_DOUBLE_EQ(calls_[k].duration, 0.25) << k;
    }
    EXPECT_TRUE(stplan::test::everySegmentValid(*setup_, *result.path));
}

TEST_F(PolicyRolloutTest, TheLastSegmentIsCutAtTheEndTime)
{
    const auto result = roll(recorded([](std::size_t) { return Eigen::Vector2d::Zero(); }), 0.3, 1.0);
    ASSERT_EQ(result.path->getStateCount(), 5u);
    EXPECT_FALSE(result.exact);
    EXPECT_FALSE(result.truncated);
    EXPECT_NEAR(result.distanceToGoal, 8.0, 1e-12);
    ASSERT_EQ(calls_.size(), 4u);
    EXPECT_NEAR(calls_.back().duration, 0.1, 1e-12);
    EXPECT_NEAR(state(result, 4).time(), 1.0, 1e-12);
    EXPECT_EQ(state(result, 4).position(), Eigen::Vector2d(1.0, 5.0));
}

TEST_F(PolicyRolloutTest, StopsBeforeTheFirstSegmentTheMotionValidatorRejects)
{
    setup_->setObstacles(world::MovingObstacles({stplan::test::movingDisc(1, {5.0, 5.0}, {0.0, 0.0}, 0.5)}));
    // A zig-zag straight at the obstacle, so that every segment's velocity differs from the one before.
    const auto zigzag = [](std::size_t k) { return Eigen::Vector2d(1.8, k % 2 == 0 ? 0.2 : -0.2); };
    const auto result = roll(recorded(zigzag), 0.1, 5.0);
    EXPECT_TRUE(result.truncated);
    EXPECT_FALSE(result.exact);
    const std::size_t n = result.path->getStateCount();
    ASSERT_GE(n, 2u);
    EXPECT_TRUE(stplan::test::everySegmentValid(*setup_, *result.path));
    // The policy was asked once more than there are segments: that last segment is the rejected one.
    ASSERT_EQ(calls_.size(), n);
    const auto &last = state(result, n - 1);
    EXPECT_LT(last.x(), 5.0 - 0.5);
    EXPECT_EQ(last.velocity(), zigzag(n - 2));  // the arriving velocity, not the rejected one
    ob::State *next = setup_->getSpaceInformation()->cloneState(&last);
    ob::State *from = setup_->getSpaceInformation()->cloneState(&last);
    from->as<StateTimeSpace::StateType>()->setVelocity(zigzag(n - 1));
    next->as<StateTimeSpace::StateType>()->set(last.position() + zigzag(n - 1) * 0.1, zigzag(n - 1), last.time() + 0.1);
    EXPECT_FALSE(setup_->getSpaceInformation()->checkMotion(from, next));
    setup_->getSpaceInformation()->freeState(next);
    setup_->getSpaceInformation()->freeState(from);
    EXPECT_NEAR(result.distanceToGoal, (last.position() - Eigen::Vector2d(9.0, 5.0)).norm(), 1e-12);
}

TEST_F(PolicyRolloutTest, ClampsVelocitiesToTheSpeedBoxAndStopsOnNonFiniteOnes)
{
    const auto answers = [](std::size_t k)
    {
        if (k == 0)
            return Eigen::Vector2d(5.0, -4.0);
        if (k == 1)
            return Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 1.0);
        return Eigen::Vector2d(0.5, 0.5);
    };
    const auto result = roll(recorded(answers), 0.5, 1.5);
    ASSERT_EQ(result.path->getStateCount(), 4u);
    EXPECT_EQ(state(result, 0).velocity(), Eigen::Vector2d(1.8, -1.8));
    EXPECT_EQ(state(result, 1).velocity(), Eigen::Vector2d::Zero());
    EXPECT_EQ(state(result, 2).velocity(), Eigen::Vector2d(0.5, 0.5));
    EXPECT_TRUE(state(result, 1).position().isApprox(Eigen::Vector2d(1.9, 4.1)));
    EXPECT_EQ(state(result, 2).position(), state(result, 1).position());
    EXPECT_TRUE(stplan::test::everySegmentValid(*setup_, *result.path));
}

TEST_F(PolicyRolloutTest, AFiredTerminationConditionOrAStartInTheGoalLeavesOnlyTheStart)
{
    const auto stopped = roll(recorded([](std::size_t) { return Eigen::Vector2d(1.8, 0.0); }), 0.1, 5.0,
                              ob::plannerAlwaysTerminatingCondition());
    EXPECT_EQ(stopped.path->getStateCount(), 1u);
    EXPECT_FALSE(stopped.exact);
    EXPECT_TRUE(calls_.empty());

    setup_->setQuery({8.9, 5.0}, {0.0, 0.0}, 0.0, {9.0, 5.0});
    const auto arrived = roll(recorded([](std::size_t) { return Eigen::Vector2d(1.8, 0.0); }), 0.1, 5.0);
    EXPECT_EQ(arrived.path->getStateCount(), 1u);
    EXPECT_TRUE(arrived.exact);
    EXPECT_TRUE(calls_.empty());
}

TEST_F(PolicyRolloutTest, ReportAddsAnExactOrAnApproximateCopyOfThePath)
{
    const auto &pdef = setup_->getProblemDefinition();
    const auto exact = roll(recorded([](std::size_t) { return Eigen::Vector2d(1.8, 0.0); }), 0.25, 5.0);
    EXPECT_EQ(PolicyRollout::report(pdef, exact, "Rollout"), ob::PlannerStatus::EXACT_SOLUTION);
    ASSERT_TRUE(pdef->hasExactSolution());
    EXPECT_NE(pdef->getSolutionPath().get(), exact.path.get());  // a copy, which a user may simplify in place
    EXPECT_EQ(pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>()->getStateCount(),
              exact.path->getStateCount());
    EXPECT_EQ(pdef->getSolutions().front().plannerName_, "Rollout");

    pdef->clearSolutionPaths();
    const auto partial = roll(recorded([](std::size_t) { return Eigen::Vector2d(0.5, 0.0); }), 0.25, 1.0);
    EXPECT_EQ(PolicyRollout::report(pdef, partial, "Rollout"), ob::PlannerStatus::APPROXIMATE_SOLUTION);
    ASSERT_TRUE(pdef->hasApproximateSolution());
    EXPECT_NEAR(pdef->getSolutionDifference(), partial.distanceToGoal, 1e-12);
    EXPECT_NEAR(partial.distanceToGoal, 7.5, 1e-12);
}

TEST_F(PolicyRolloutTest, PlannerDataIsAChainFromTheStartToTheGoal)
{
    for (const double speed : {1.8, 0.5})
    {
        const auto result = roll(recorded([speed](std::size_t) { return Eigen::Vector2d(speed, 0.0); }), 0.5, 5.0);
        ob::PlannerData data(setup_->getSpaceInformation());
        PolicyRollout::addToPlannerData(*result.path, result.exact, data);
        const unsigned int n = static_cast<unsigned int>(result.path->getStateCount());
        ASSERT_EQ(data.numVertices(), n) << speed;
        EXPECT_EQ(data.numEdges(), n - 1) << speed;
        EXPECT_EQ(data.numStartVertices(), 1u) << speed;
        EXPECT_EQ(data.numGoalVertices(), result.exact ? 1u : 0u) << speed;
        for (unsigned int i = 1; i < n; ++i)
            EXPECT_TRUE(data.edgeExists(i - 1, i)) << speed << " " << i;
    }
}

TEST(PolicyRolloutFastestToward, DrivesAtTheSpeedLimitWithoutOvershooting)
{
    EXPECT_TRUE(PolicyRollout::fastestToward({0.0, 0.0}, {4.0, 1.0}, 1.8, 0.1).isApprox(Eigen::Vector2d(1.8, 0.45)));
    // Closer than one period at vMax: exactly onto the target within the duration.
    EXPECT_TRUE(PolicyRollout::fastestToward({0.0, 0.0}, {0.05, -0.02}, 1.8, 0.1).isApprox(Eigen::Vector2d(0.5, -0.2)));
    EXPECT_EQ(PolicyRollout::fastestToward({3.0, 3.0}, {3.0, 3.0}, 1.8, 0.1), Eigen::Vector2d::Zero());
}
