# The planners, one folder per family (the same folders in include/stplan/planners/ and src/):
#   frontend/   the paper's front end, ST-FE: A* over the timed triangle graph
#   reactive/   the reactive policies rolled out over the horizon: WG, VO, DC and their base PolicyPlanner
#   reference/  the reference planners: SIPP and its safe intervals, ST-RRT*, the straight line
#   wrappers/   planners around another planner: OMPL's planners behind ValidatedPlanner, the optimizing decorator
# and at the top the registry of names and the query every planner reads. CGAL stays in src/ (src/CgalTypes.h).
stplan_add_library(planners
    src/PlannerRegistry.cpp
    src/PlanningQuery.cpp
    # frontend: ST-FE, its search and its timed triangle graph
    src/frontend/StateTimeAStar.cpp
    src/frontend/TimedGraphAStar.cpp
    src/frontend/TimedTriangleGraph.cpp
    src/frontend/TriangleSlice.cpp
    src/frontend/TriangleSliceRepair.cpp
    # reactive policies
    src/reactive/PolicyPlanner.cpp
    src/reactive/PolicyRollout.cpp
    src/reactive/VelocitySelection.cpp
    src/reactive/WaitAndGoPlanner.cpp
    src/reactive/VelocityObstaclePlanner.cpp
    src/reactive/DynamicChannelPlanner.cpp
    # reference planners
    src/reference/StraightLinePlanner.cpp
    src/reference/SafeIntervals.cpp
    src/reference/SafeIntervalPlanner.cpp
    src/reference/SpaceTimeRRTstar.cpp
    # wrappers
    src/wrappers/OmplPlanners.cpp
    src/wrappers/OptimizingPlanner.cpp
)
target_include_directories(stplan_planners PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(stplan_planners PUBLIC stplan::ompl_ext stplan::optimization ompl::ompl PRIVATE CGAL::CGAL stplan_warnings)
