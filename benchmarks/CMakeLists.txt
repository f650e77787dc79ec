# The closed-loop evaluation and benchmark runners, used by the stplan tool and by the tests.
add_library(stplan_benchmarks
    src/ClosedLoopRunner.cpp
    src/FeasibilityCeiling.cpp
    src/ConfiguredPlanner.cpp
    src/EvalOptionTable.cpp
    src/EvalReport.cpp
    src/CommandLine.cpp
    src/TextValues.cpp
    src/ScenarioSnapshot.cpp
    src/TrialBatch.cpp
    src/ProgressLine.cpp
    src/BatchFiles.cpp
    src/BenchmarkRunner.cpp
)
add_library(stplan::benchmarks ALIAS stplan_benchmarks)
target_include_directories(stplan_benchmarks PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(stplan_benchmarks PUBLIC stplan::planners stplan::scenarios PRIVATE stplan_warnings)
target_compile_definitions(stplan_benchmarks PRIVATE STPLAN_DATA_DIR="${STPLAN_DATA_DIR}")

add_executable(stplan src/main.cpp)
target_link_libraries(stplan PRIVATE stplan_benchmarks stplan_warnings)
stplan_link_sanitizer_defaults(stplan)
# The tool needs its runner library at run time: install both (the library has no public headers to install).
install(TARGETS stplan stplan_benchmarks
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# Google Benchmark micro-benchmarks (run them from a Release build).
add_executable(stplan_frontend_benchmark src/FrontEndBenchmark.cpp)
target_link_libraries(stplan_frontend_benchmark PRIVATE stplan_benchmarks benchmark::benchmark stplan_warnings)
target_compile_definitions(stplan_frontend_benchmark PRIVATE STPLAN_DATA_DIR="${STPLAN_DATA_DIR}")
stplan_link_sanitizer_defaults(stplan_frontend_benchmark)
add_executable(stplan_backend_benchmark src/BackEndBenchmark.cpp)
target_link_libraries(stplan_backend_benchmark PRIVATE stplan_benchmarks benchmark::benchmark stplan_warnings)
target_compile_definitions(stplan_backend_benchmark PRIVATE STPLAN_DATA_DIR="${STPLAN_DATA_DIR}")
stplan_link_sanitizer_defaults(stplan_backend_benchmark)
add_executable(stplan_scaling_benchmark src/ScalingBenchmark.cpp)
target_link_libraries(stplan_scaling_benchmark PRIVATE stplan_benchmarks benchmark::benchmark stplan_warnings)
target_compile_definitions(stplan_scaling_benchmark PRIVATE STPLAN_DATA_DIR="${STPLAN_DATA_DIR}")
stplan_link_sanitizer_defaults(stplan_scaling_benchmark)

# stplan_path_check: every registered planner's output checked, segment by segment, by a test written apart from the
# exact motion validator (a tool for long runs, not a CI test; `stplan_path_check --help` lists its options).
add_executable(stplan_path_check src/IndependentPathCheck.cpp)
target_link_libraries(stplan_path_check PRIVATE stplan::planners stplan::scenarios stplan_warnings)
target_compile_definitions(stplan_path_check PRIVATE STPLAN_DATA_DIR="${STPLAN_DATA_DIR}")
stplan_link_sanitizer_defaults(stplan_path_check)
