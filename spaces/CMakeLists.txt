add_library(stplan_spaces
    src/StateTimeSpace.cpp
    src/StateTimeProjection.cpp
)
add_library(stplan::spaces ALIAS stplan_spaces)
set_target_properties(stplan_spaces PROPERTIES EXPORT_NAME spaces OUTPUT_NAME stplan_spaces)
target_include_directories(stplan_spaces PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(stplan_spaces PUBLIC stplan::world ompl::ompl Eigen3::Eigen PRIVATE stplan_warnings)
