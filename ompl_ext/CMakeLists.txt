add_library(stplan_ompl_ext
    # OMPL interfaces over the world model (world/)
    src/StateTimeValidityChecker.cpp
    src/StateTimeMotionValidator.cpp
    src/StateTimeGoalRegion.cpp
    src/ValidatedPlanner.cpp
    src/StateTimeSetup.cpp
    src/ArrivalTimeObjective.cpp
)
add_library(stplan::ompl_ext ALIAS stplan_ompl_ext)
set_target_properties(stplan_ompl_ext PROPERTIES EXPORT_NAME ompl_ext OUTPUT_NAME stplan_ompl_ext)
target_include_directories(stplan_ompl_ext PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(stplan_ompl_ext PUBLIC stplan::world stplan::spaces ompl::ompl Eigen3::Eigen PRIVATE stplan_warnings)
