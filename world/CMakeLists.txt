# The world model: moving obstacles and their tracks, static polygons, the workspace boundary, observations and the
# constant-velocity prediction, and the project's error types. Nothing of OMPL: the scenario sources build on this
# alone, and spaces/ and ompl_ext/ build on it.
stplan_add_library(world
    # moving obstacles
    src/ObstacleTrack.cpp
    src/MovingObstacles.cpp
    src/MovingObstacleGrid.cpp
    # the map: boundary and static polygons
    src/WorkspaceBoundary.cpp
    src/SegmentDistance.cpp
    src/StaticPolygon.cpp
    src/StaticObstacles.cpp
    # what the robot sees, and what it predicts
    src/World.cpp
    src/ConstantVelocityPredictor.cpp
)
target_link_libraries(stplan_world PUBLIC Eigen3::Eigen PRIVATE stplan_warnings)
