// A downstream user: plan one state-time query past a crossing obstacle with the installed stplan.
#include <stplan/ompl_ext/StateTimeSetup.h>
#include <stplan/planners/reference/StraightLinePlanner.h>
#include <stplan/world/MovingObstacles.h>
#include <stplan/world/RobotLimits.h>
#include <stplan/world/WorkspaceBoundary.h>

#include <iostream>
#include <memory>

int main()
{
    namespace ext = stplan::ext;
    namespace world = stplan::world;
    ext::StateTimeSetup setup(world::WorkspaceBoundary::rectangle({0, 0}, {10, 10}), world::RobotLimits{1.8, 0.3});
    world::ObstacleTrack obstacle(1, 0.3);
    obstacle.addSample(0.0, Eigen::Vector2d(5.0, 9.0));
    obstacle.setTailVelocity(Eigen::Vector2d(1.0, 0.0));
    setup.setObstacles(world::MovingObstacles({obstacle}));
    setup.setQuery({0.0, 5.0}, {0.0, 0.0}, 0.0, {10.0, 5.0});
    setup.setPlanner(std::make_shared<stplan::planners::StraightLinePlanner>(setup.getSpaceInformation()));
    const auto status = setup.solve(1.0);
    std::cout << (status == ompl::base::PlannerStatus::EXACT_SOLUTION ? "exact solution" : "no exact solution")
              << " with " << setup.getSolutionPath().getStateCount() << " states\n";
    return status == ompl::base::PlannerStatus::EXACT_SOLUTION ? 0 : 1;
}
