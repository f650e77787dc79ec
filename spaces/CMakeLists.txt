stplan_add_library(spaces
    src/StateTimeSpace.cpp
    src/StateTimeProjection.cpp
)
target_link_libraries(stplan_spaces PUBLIC stplan::world ompl::ompl Eigen3::Eigen PRIVATE stplan_warnings)
