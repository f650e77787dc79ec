stplan_add_library(ompl_ext
    # OMPL interfaces over the world model (world/)
    src/StateTimeValidityChecker.cpp
    src/StateTimeMotionValidator.cpp
    src/StateTimeGoalRegion.cpp
    src/ValidatedPlanner.cpp
    src/StateTimeSetup.cpp
    src/ArrivalTimeObjective.cpp
)
target_link_libraries(stplan_ompl_ext PUBLIC stplan::world stplan::spaces ompl::ompl Eigen3::Eigen PRIVATE stplan_warnings)
