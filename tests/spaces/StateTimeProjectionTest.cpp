#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <memory>
#include <vector>

#include "common/OffsetSpace.h"
#include "stplan/spaces/StateTimeProjection.h"
#include "stplan/spaces/StateTimeSpace.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using stplan::spaces::StateTimeProjection;
using stplan::spaces::StateTimeSpace;
using stplan::test::offsetSpace;

namespace
{
Eigen::VectorXd projected(const ob::ProjectionEvaluator &projection, const ob::State *state)
{
    Eigen::VectorXd values(projection.getDimension());
    projection.project(state, values);
    return values;
}
}  // namespace

TEST(StateTimeProjection, IsTheDefaultProjectionTheSpaceRegisters)
{
    const auto space = offsetSpace();
    ASSERT_TRUE(space->hasDefaultProjection());
    const ob::ProjectionEvaluatorPtr projection = space->getDefaultProjection();
    EXPECT_NE(dynamic_cast<const StateTimeProjection *>(projection.get()), nullptr);
    EXPECT_EQ(projection->getDimension(), 3u);
    // The space's setup() ran the projection's: its cell sizes are those of defaultCellSizes(), not inferred ones.
    EXPECT_NO_THROW(projection->checkCellSizes());
    EXPECT_FALSE(projection->userConfigured());
}

TEST(StateTimeProjection, ProjectsPositionAndTimeAndLeavesVelocityOut)
{
    const auto space = offsetSpace();
    const StateTimeProjection projection(space.get());
    EXPECT_EQ(projection.getDimension(), 3u);
    ob::ScopedState<StateTimeSpace> s(space);
    const std::vector<std::pair<Eigen::Vector2d, double>> places = {
        {{-1.0, 2.0}, 3.0}, {{9.0, 12.0}, 8.0}, {{2.25, 7.5}, 4.125}, {{-0.5, 11.0}, 7.75}};
    for (const auto &[position, time] : places)
    {
        s->set(position, {1.5, -1.5}, time);
        const Eigen::VectorXd p = projected(projection, s.get());
        EXPECT_EQ(p(0), position.x());
        EXPECT_EQ(p(1), position.y());
        EXPECT_EQ(p(2), time);
        // The velocity annotates the motion, it is not a place: any other velocity projects to the same point.
        s->setVelocity(-0.75, 0.0);
        EXPECT_EQ(projected(projection, s.get()), p);
    }
}

TEST(StateTimeProjection, DefaultCellSizesAreATwentiethOfThePositionBoundsAndTheTimeWindow)
{
    // offsetSpace(): [-1, 9] x [2, 12] m and [3, 8] s, so cells of 0.5 m, 0.5 m and 0.25 s.
    const auto space = offsetSpace();
    const std::vector<double> &registered = space->getDefaultProjection()->getCellSizes();
    ASSERT_EQ(registered.size(), 3u);
    EXPECT_DOUBLE_EQ(registered[0], 10.0 / 20.0);
    EXPECT_DOUBLE_EQ(registered[1], 10.0 / 20.0);
    EXPECT_DOUBLE_EQ(registered[2], 5.0 / 20.0);

    // They follow the space's bounds: a wider workspace and a longer window give larger cells.
    space->setPositionBounds({0.0, 0.0}, {40.0, 10.0});
    space->setTimeBounds(10.0, 30.0);
    StateTimeProjection projection(space.get());
    projection.defaultCellSizes();
    ASSERT_EQ(projection.getCellSizes().size(), 3u);
    EXPECT_DOUBLE_EQ(projection.getCellSizes(0), 2.0);
    EXPECT_DOUBLE_EQ(projection.getCellSizes(1), 0.5);
    EXPECT_DOUBLE_EQ(projection.getCellSizes(2), 1.0);
}

TEST(StateTimeProjection, GridCoordinatesSeparatePlacesAndTimesButNotVelocities)
{
    // OMPL's grid planners (KPIECE1, SBL, ProjEST, ...) key their cells by floor(projection / cell size).
    const auto space = offsetSpace();
    const ob::ProjectionEvaluatorPtr projection = space->getDefaultProjection();
    ob::ScopedState<StateTimeSpace> s(space);
    Eigen::VectorXi cell(3);
    Eigen::VectorXi other(3);
    s->set({2.2, 5.0}, {1.0, -1.0}, 7.1);
    projection->computeCoordinates(s.get(), cell);
    EXPECT_EQ(cell, Eigen::Vector3i(4, 10, 28));
    s->setVelocity(-1.5, 1.5);
    projection->computeCoordinates(s.get(), other);
    EXPECT_EQ(other, cell);
    s->setTime(7.1 + 0.25);  // one time cell later, at the same place
    projection->computeCoordinates(s.get(), other);
    EXPECT_EQ(other, Eigen::Vector3i(4, 10, 29));
    s->set({2.2 + 0.5, 5.0}, {1.0, -1.0}, 7.1);  // one cell further in x, at the same time
    projection->computeCoordinates(s.get(), other);
    EXPECT_EQ(other, Eigen::Vector3i(5, 10, 28));
}

TEST(StateTimeProjection, KpieceTakesItAsItsProjectionAndSolvesAFreeQuery)
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(3);
    const auto space = offsetSpace();
    og::SimpleSetup setup(space);
    setup.setStateValidityChecker([](const ob::State *) { return true; });
    ob::ScopedState<StateTimeSpace> start(space);
    ob::ScopedState<StateTimeSpace> goal(space);
    start->set({0.0, 5.0}, {0.0, 0.0}, 3.0);
    goal->set({6.0, 9.0}, {0.0, 0.0}, 6.0);
    setup.setStartAndGoalStates(start, goal, 0.5);
    const auto planner = std::make_shared<og::KPIECE1>(setup.getSpaceInformation());
    setup.setPlanner(planner);
    setup.setup();
    // Without a projection of its own, KPIECE1 uses the space's default one.
    EXPECT_EQ(planner->getProjectionEvaluator(), space->getDefaultProjection());
    ob::IterationTerminationCondition iterations(10000);
    ASSERT_EQ(setup.solve(iterations), ob::PlannerStatus::EXACT_SOLUTION);
    const og::PathGeometric &path = setup.getSolutionPath();
    ASSERT_GE(path.getStateCount(), 2u);
    EXPECT_LE(space->distance(path.getState(path.getStateCount() - 1), goal.get()), 0.5);
}
