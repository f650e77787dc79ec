# stplan_add_test(NAME file.cpp [LIBS ...]): one GoogleTest executable, discovered by ctest.
function(stplan_add_test name file)
    cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
    add_executable(${name} ${file})
    target_link_libraries(${name} PRIVATE GTest::gtest_main stplan_warnings ${ARG_LIBS})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE
        STPLAN_TEST_RESOURCES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/resources"
        STPLAN_DATA_DIR="${STPLAN_DATA_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
    stplan_link_sanitizer_defaults(${name})
endfunction()

# world (the moving-obstacle model; the broad phase and the static polygons are checked against ompl_ext's validators)
stplan_add_test(RelativeMotionTest world/RelativeMotionTest.cpp LIBS stplan::world)
stplan_add_test(ObstacleTrackTest world/ObstacleTrackTest.cpp LIBS stplan::world)
stplan_add_test(WorkspaceBoundaryTest world/WorkspaceBoundaryTest.cpp LIBS stplan::world)
stplan_add_test(WorldTest world/WorldTest.cpp LIBS stplan::world)
stplan_add_test(MovingObstacleGridTest world/MovingObstacleGridTest.cpp LIBS stplan::ompl_ext)
stplan_add_test(StaticObstaclesTest world/StaticObstaclesTest.cpp LIBS stplan::ompl_ext)

# spaces
stplan_add_test(StateTimeSpaceTest spaces/StateTimeSpaceTest.cpp LIBS stplan::spaces)
stplan_add_test(StateTimeProjectionTest spaces/StateTimeProjectionTest.cpp LIBS stplan::spaces)

# ompl_ext
stplan_add_test(StateTimeMotionValidatorTest ompl_ext/StateTimeMotionValidatorTest.cpp LIBS stplan::ompl_ext)
stplan_add_test(StateTimeValidityCheckerTest ompl_ext/StateTimeValidityCheckerTest.cpp LIBS stplan::ompl_ext)
stplan_add_test(ArrivalTimeObjectiveTest ompl_ext/ArrivalTimeObjectiveTest.cpp LIBS stplan::ompl_ext)
# StateTimeSetup's guard: checked with OMPL's planners and with stplan's own (which it leaves alone)
stplan_add_test(StateTimeSetupTest ompl_ext/StateTimeSetupTest.cpp LIBS stplan::planners)

# scenarios (the simulation generator and the dataset readers)
stplan_add_test(SimulationGeneratorTest scenarios/SimulationGeneratorTest.cpp LIBS stplan::scenarios)
stplan_add_test(EthUcyReaderTest scenarios/EthUcyReaderTest.cpp LIBS stplan::scenarios)
stplan_add_test(YamlScenarioReaderTest scenarios/YamlScenarioReaderTest.cpp LIBS stplan::scenarios)
stplan_add_test(ScenarioCatalogTest scenarios/ScenarioCatalogTest.cpp LIBS stplan::scenarios)
stplan_add_test(BoundaryCircleRuleTest scenarios/BoundaryCircleRuleTest.cpp LIBS stplan::scenarios)

# planners
stplan_add_test(StraightLinePlannerTest planners/StraightLinePlannerTest.cpp LIBS stplan::planners)
stplan_add_test(StateTimeAStarTest planners/StateTimeAStarTest.cpp LIBS stplan::planners stplan::scenarios)
stplan_add_test(SafeIntervalPlannerTest planners/SafeIntervalPlannerTest.cpp LIBS stplan::planners stplan::scenarios)
stplan_add_test(SpaceTimeRRTstarTest planners/SpaceTimeRRTstarTest.cpp LIBS stplan::planners stplan::scenarios)
stplan_add_test(OptimizingPlannerTest planners/OptimizingPlannerTest.cpp LIBS stplan::planners)
stplan_add_test(WaitAndGoTest planners/WaitAndGoTest.cpp LIBS stplan::planners)
stplan_add_test(VelocityObstacleTest planners/VelocityObstacleTest.cpp LIBS stplan::planners)
stplan_add_test(DynamicChannelTest planners/DynamicChannelTest.cpp LIBS stplan::planners)
stplan_add_test(OmplPlannersTest planners/OmplPlannersTest.cpp LIBS stplan::planners)
stplan_add_test(PlanningQueryTest planners/PlanningQueryTest.cpp LIBS stplan::planners)
stplan_add_test(PolicyPlannerTest planners/PolicyPlannerTest.cpp LIBS stplan::planners)
# the planners' private building blocks, reached in planners/src/ (the triangle graph's header names CGAL types)
stplan_add_test(TimedTriangleGraphTest planners/TimedTriangleGraphTest.cpp LIBS stplan::planners CGAL::CGAL)
target_include_directories(TimedTriangleGraphTest PRIVATE ${PROJECT_SOURCE_DIR}/planners/src)
stplan_add_test(VelocitySelectionTest planners/VelocitySelectionTest.cpp LIBS stplan::planners)
target_include_directories(VelocitySelectionTest PRIVATE ${PROJECT_SOURCE_DIR}/planners/src)
stplan_add_test(PolicyRolloutTest planners/PolicyRolloutTest.cpp LIBS stplan::planners)
target_include_directories(PolicyRolloutTest PRIVATE ${PROJECT_SOURCE_DIR}/planners/src)
# every registered planner, one ctest test each (at least 50 queries, every returned segment checked)
stplan_add_test(AllPlannersTest planners/AllPlannersTest.cpp LIBS stplan::planners stplan::scenarios)

# optimization (the back end; the residual tests reach the private headers in optimization/src/)
stplan_add_test(FactorJacobianTest optimization/FactorJacobianTest.cpp LIBS stplan::optimization Ceres::ceres)
target_include_directories(FactorJacobianTest PRIVATE ${PROJECT_SOURCE_DIR}/optimization/src)
stplan_add_test(ChainLevenbergMarquardtTest optimization/ChainLevenbergMarquardtTest.cpp LIBS stplan::optimization Ceres::ceres)
target_include_directories(ChainLevenbergMarquardtTest PRIVATE ${PROJECT_SOURCE_DIR}/optimization/src)
stplan_add_test(GpPriorTest optimization/GpPriorTest.cpp LIBS stplan::optimization)
stplan_add_test(TimedEsdfTest optimization/TimedEsdfTest.cpp LIBS stplan::optimization)
stplan_add_test(SupportTrajectoryTest optimization/SupportTrajectoryTest.cpp LIBS stplan::optimization)
stplan_add_test(TrajectoryOptimizerTest optimization/TrajectoryOptimizerTest.cpp LIBS stplan::planners stplan::scenarios)

# benchmarks (the closed-loop runner and the command line)
stplan_add_test(ClosedLoopRunnerTest benchmarks/ClosedLoopRunnerTest.cpp LIBS stplan::benchmarks)
stplan_add_test(CommandLineTest benchmarks/CommandLineTest.cpp LIBS stplan::benchmarks)
stplan_add_test(BatchFilesTest benchmarks/BatchFilesTest.cpp LIBS stplan::benchmarks)
stplan_add_test(FeasibilityCeilingTest benchmarks/FeasibilityCeilingTest.cpp LIBS stplan::benchmarks)
stplan_add_test(BenchmarkRunnerTest benchmarks/BenchmarkRunnerTest.cpp LIBS stplan::benchmarks)
target_compile_definitions(BenchmarkRunnerTest PRIVATE STPLAN_CONFIGURED_OMPL_VERSION="${ompl_VERSION}")
stplan_add_test(EvalOptionTableTest benchmarks/EvalOptionTableTest.cpp LIBS stplan::benchmarks)
# stplan_path_check's segment check (a header beside the tool)
stplan_add_test(IndependentSegmentCheckTest benchmarks/IndependentSegmentCheckTest.cpp LIBS stplan::ompl_ext)
target_include_directories(IndependentSegmentCheckTest PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks/src)

# Every public header compiled on its own, the forwarding headers of the old paths too: one generated translation unit
# per header, so that a header that does not include what it uses fails the build (and this test).
set(STPLAN_HEADER_CHECK_DIR ${CMAKE_CURRENT_BINARY_DIR}/header_check)
set(STPLAN_HEADER_CHECK_SOURCES)
foreach(module world spaces ompl_ext optimization planners scenarios benchmarks)
    file(GLOB_RECURSE module_headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/${module}/include
         ${PROJECT_SOURCE_DIR}/${module}/include/*.h)
    foreach(header IN LISTS module_headers)
        string(REGEX REPLACE "\\.h$" ".cpp" unit ${STPLAN_HEADER_CHECK_DIR}/${header})
        file(CONFIGURE OUTPUT ${unit} CONTENT "#include \"${header}\"\n" @ONLY)
        list(APPEND STPLAN_HEADER_CHECK_SOURCES ${unit})
    endforeach()
endforeach()
add_library(stplan_header_check OBJECT ${STPLAN_HEADER_CHECK_SOURCES})
target_link_libraries(stplan_header_check PRIVATE stplan::benchmarks stplan::planners stplan::scenarios stplan_warnings)
add_test(NAME PublicHeadersSelfContained
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target stplan_header_check)
set_tests_properties(PublicHeadersSelfContained PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# The fuzz harnesses' corpora, replayed through the harnesses with this build.
add_subdirectory(fuzz)

# A downstream CMake project configured and built against the installed tree.
add_test(NAME CmakeExport
         COMMAND ${CMAKE_COMMAND}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DBINARY_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cmake_export
                 -DOMPL_DIR=${ompl_DIR}
                 "-DCONSUMER_FLAGS=$<$<BOOL:${STPLAN_SANITIZE}>:-fsanitize=address,undefined,float-cast-overflow>"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export/run.cmake)
set_tests_properties(CmakeExport PROPERTIES TIMEOUT 900)

# The reproduction pipeline end to end in its reduced form (a few trials): sweeps, merge-free CSVs, figures, tables.
add_test(NAME ReproductionQuick
         COMMAND ${CMAKE_COMMAND} -E env STPLAN=$<TARGET_FILE:stplan>
                 bash ${PROJECT_SOURCE_DIR}/scripts/reproduce.sh --quick --jobs 2
                 --out ${CMAKE_CURRENT_BINARY_DIR}/reproduction_quick)
set_tests_properties(ReproductionQuick PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE FIXTURES_SETUP reproduction)
add_test(NAME ReproductionQuickFigures
         COMMAND ${CMAKE_COMMAND} -E env bash -c
                 "for f in sweep_obstacles sweep_safe_distance sweep_v_max sequences trajectory_students003 trajectory_biwi_hotel; do test -s ${CMAKE_CURRENT_BINARY_DIR}/reproduction_quick/figures/$f.png || { echo missing $f.png; exit 1; }; done; grep -q '| stu003 |' ${CMAKE_CURRENT_BINARY_DIR}/reproduction_quick/tables.md && grep -q '^Failed but feasible' ${CMAKE_CURRENT_BINARY_DIR}/reproduction_quick/tables.md && grep -q '| SIPP | .* | feasible |$' ${CMAKE_CURRENT_BINARY_DIR}/reproduction_quick/tables.md")
set_tests_properties(ReproductionQuickFigures PROPERTIES FIXTURES_REQUIRED reproduction)

# scripts/sweep_parallel.sh: a small sweep as 4 shards under GNU parallel, merged, equal to the single run up to
# the timing columns (docs/PARALLEL.md); then a resumed run, a refused --out and a failing shard's message.
add_test(NAME SweepParallel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/sweep_parallel_test.sh $<TARGET_FILE:stplan>
                 ${CMAKE_CURRENT_BINARY_DIR}/sweep_parallel)
set_tests_properties(SweepParallel PROPERTIES TIMEOUT 300)

# scripts/failure_taxonomy.py on a hand-made folder of known failures (Debian's python3 with matplotlib, as the
# reproduction's scripts).
add_test(NAME FailureTaxonomy COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/failure_taxonomy_test.py)
set_tests_properties(FailureTaxonomy PROPERTIES TIMEOUT 120)

# The scripts' bounds on what their work may grow to (docs/DESIGN.md 8.2.1): the sign test, the closest approach, the
# GIF options.
add_test(NAME ScriptBounds COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/script_bounds_test.py)
set_tests_properties(ScriptBounds PROPERTIES TIMEOUT 120)

# docs/EXTENDING.md's C++ sketches, extracted from the guide and compiled against the real headers and libraries.
add_subdirectory(docs)
