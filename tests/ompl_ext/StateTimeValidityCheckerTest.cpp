#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/ompl_ext/StateTimeValidityChecker.h"
#include "stplan/world/Exception.h"

using namespace stplan::ext;
using namespace stplan::world;
using stplan::spaces::StateTimeSpace;
namespace ob = ompl::base;

TEST(StateTimeValidityChecker, ChecksBoundaryObstaclesAndSpeed)
{
    ObstacleTrack walker(1, 0.4);
    walker.addSample(0.0, {2.0, 0.0});
    walker.setTailVelocity({0.0, 1.0});
    StateTimeSetup setup(WorkspaceBoundary::circle({0.0, 0.0}, 5.0), RobotLimits{1.5, 0.4});
    setup.setObstacles(MovingObstacles({walker}));
    const auto si = setup.getSpaceInformation();
    ob::ScopedState<StateTimeSpace> s(setup.getStateTimeSpace());

    s->set({2.0, 2.0}, {0.0, 0.0}, 0.0);
    EXPECT_TRUE(si->isValid(s.get()));
    // The walker is nearer than the circle: 2 m away minus its 0.4 m safe distance.
    EXPECT_NEAR(si->getStateValidityChecker()->clearance(s.get()), 1.6, 1e-12);
    s->setTime(2.0);  // the walker is at (2, 2) now
    EXPECT_FALSE(si->isValid(s.get()));
    EXPECT_NEAR(si->getStateValidityChecker()->clearance(s.get()), -0.4, 1e-12);
    s->set({2.0, 2.39}, {0.0, 0.0}, 2.0);
    EXPECT_FALSE(si->isValid(s.get()));
    s->set({2.0, 2.5}, {0.0, 0.0}, 2.0);
    EXPECT_TRUE(si->isValid(s.get()));
    s->set({4.0, 4.0}, {0.0, 0.0}, 0.0);
    EXPECT_FALSE(si->isValid(s.get()));  // outside the circle
    s->set({0.0, 0.0}, {1.6, 0.0}, 0.0);
    EXPECT_FALSE(si->isValid(s.get()));  // over vMax per axis
    s->set({0.0, 0.0}, {1.5, -1.5}, 0.0);
    EXPECT_TRUE(si->isValid(s.get()));
    double distance = 0.0;
    EXPECT_TRUE(si->getStateValidityChecker()->isValid(s.get(), distance));
    EXPECT_NEAR(distance, 2.0 - 0.4, 1e-12);
}

TEST(StateTimeValidityChecker, RequiresAStateTimeSpace)
{
    auto plain = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::RealVectorStateSpace>(2));
    auto environment = std::make_shared<DynamicEnvironment>(WorkspaceBoundary::circle({0, 0}, 1.0), MovingObstacles());
    EXPECT_THROW(StateTimeValidityChecker(plain, environment), stplan::world::Exception);
}
