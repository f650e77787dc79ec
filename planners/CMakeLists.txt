add_library(stplan_planners
    src/StraightLinePlanner.cpp
    src/PlannerRegistry.cpp
    src/OptimizingPlanner.cpp
    src/TimedTriangleGraph.cpp
    src/StateTimeAStar.cpp
    src/PlanningQuery.cpp
    src/PolicyPlanner.cpp
    src/PolicyRollout.cpp
    src/VelocitySelection.cpp
    src/WaitAndGoPlanner.cpp
    src/VelocityObstaclePlanner.cpp
    src/DynamicChannelPlanner.cpp
    src/OmplPlanners.cpp
    src/SafeIntervals.cpp
    src/SafeIntervalPlanner.cpp
    src/SpaceTimeRRTstar.cpp
)
add_library(stplan::planners ALIAS stplan_planners)
set_target_properties(stplan_planners PROPERTIES EXPORT_NAME planners OUTPUT_NAME stplan_planners)
target_include_directories(stplan_planners PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(stplan_planners PUBLIC stplan::ompl_ext stplan::optimization ompl::ompl PRIVATE CGAL::CGAL stplan_warnings)
