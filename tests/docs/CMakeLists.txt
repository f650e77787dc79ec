# The C++ sketches of docs/EXTENDING.md, extracted at configure time and compiled against the real headers and
# libraries, so that the guide cannot drift from the code. Every ```cpp block there follows a line
# `<!-- compiled: NAME -->`; NAME is where the block is written below ${CMAKE_CURRENT_BINARY_DIR}/sketches, and
# preludes/NAME.before and .after, where they exist, hold the includes and the enclosing scope a fragment needs.
include(${CMAKE_CURRENT_SOURCE_DIR}/ExtractSketches.cmake)

set(STPLAN_EXTENDING_DOC ${PROJECT_SOURCE_DIR}/docs/EXTENDING.md)
set(STPLAN_SKETCH_DIR ${CMAKE_CURRENT_BINARY_DIR}/sketches)

# Whole files of the guide, built into ExtendingSketchesTest and run: the two planners, their registration, the
# planner's test, the CSV reader and the cost term.
set(STPLAN_SKETCH_SOURCES
    planners/src/reference/DelayedStraightPlanner.cpp
    planners/src/reactive/SideStepPlanner.cpp
    fragments/registration.cpp
    tests/planners/DelayedStraightPlannerTest.cpp
    scenarios/src/CsvTrackReader.cpp
    optimization/src/factors/AccelerationLimitFactor.cpp)
# Fragments of files that exist (ScenarioCatalog.cpp, TrajectoryOptimizer.cpp, OptimizingPlanner.*,
# FactorJacobianTest.cpp), compiled only: their preludes stand in for the private parts they sit in.
set(STPLAN_SKETCH_FRAGMENTS
    fragments/catalog_csv.cpp
    fragments/add_motion.cpp
    fragments/options_is_valid.cpp
    fragments/optimizing_planner_constructor.cpp
    fragments/optimizing_planner_setter.cpp
    fragments/factor_jacobian_test.cpp)
# Headers, included by the sources above.
set(STPLAN_SKETCH_HEADERS
    planners/include/stplan/planners/reference/DelayedStraightPlanner.h
    planners/include/stplan/planners/reactive/SideStepPlanner.h
    scenarios/include/stplan/scenarios/CsvTrackReader.h
    optimization/src/factors/AccelerationLimitFactor.h
    fragments/options_fields.h
    fragments/optimizing_planner_members.h)
set(STPLAN_SKETCH_EXPECTED ${STPLAN_SKETCH_SOURCES} ${STPLAN_SKETCH_FRAGMENTS} ${STPLAN_SKETCH_HEADERS})

stplan_extract_sketches(${STPLAN_EXTENDING_DOC} ${STPLAN_SKETCH_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/preludes
                        stplan_sketch_names)
stplan_check_sketches(${STPLAN_EXTENDING_DOC} "${stplan_sketch_names}" "${STPLAN_SKETCH_EXPECTED}")

list(TRANSFORM STPLAN_SKETCH_SOURCES PREPEND ${STPLAN_SKETCH_DIR}/)
list(TRANSFORM STPLAN_SKETCH_FRAGMENTS PREPEND ${STPLAN_SKETCH_DIR}/)
set(stplan_sketch_includes
    ${STPLAN_SKETCH_DIR}
    ${STPLAN_SKETCH_DIR}/planners/include
    ${STPLAN_SKETCH_DIR}/scenarios/include
    ${STPLAN_SKETCH_DIR}/optimization/src
    ${PROJECT_SOURCE_DIR}/planners/src
    ${PROJECT_SOURCE_DIR}/optimization/src
    ${PROJECT_SOURCE_DIR}/tests)

add_library(stplan_extending_fragments OBJECT ${STPLAN_SKETCH_FRAGMENTS})
target_include_directories(stplan_extending_fragments PRIVATE ${stplan_sketch_includes})
target_link_libraries(stplan_extending_fragments PRIVATE stplan::planners stplan::scenarios Ceres::ceres GTest::gtest
                                                         stplan_warnings)

add_executable(ExtendingSketchesTest ExtendingSketchesTest.cpp ${STPLAN_SKETCH_SOURCES})
target_include_directories(ExtendingSketchesTest PRIVATE ${stplan_sketch_includes})
target_link_libraries(ExtendingSketchesTest PRIVATE GTest::gtest_main stplan::planners stplan::scenarios Ceres::ceres
                                                    stplan_warnings)
add_dependencies(ExtendingSketchesTest stplan_extending_fragments)
gtest_discover_tests(ExtendingSketchesTest DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
stplan_link_sanitizer_defaults(ExtendingSketchesTest)

# The guide marks exactly the sketches built here (a block removed or renamed fails, not only at the next configure).
string(REPLACE ";" "|" stplan_sketch_expected_arg "${STPLAN_SKETCH_EXPECTED}")
add_test(NAME ExtendingSketchesMarked
         COMMAND ${CMAKE_COMMAND} -DDOC=${STPLAN_EXTENDING_DOC} "-DEXPECTED=${stplan_sketch_expected_arg}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/ExtractSketches.cmake)
