# Installs the build tree into a scratch prefix, then configures, builds and runs a tiny downstream project that
# uses find_package(stplan) and links stplan::stplan, and runs the installed stplan tool. OMPL_DIR: the OMPL config
# folder of the build, which the consumer must find too.
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BINARY_DIR}" --prefix "${WORK_DIR}/prefix"
                RESULT_VARIABLE result OUTPUT_QUIET)
if(NOT result EQUAL 0)
    message(FATAL_ERROR "install failed: ${result}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/cmake_export/consumer" -B "${WORK_DIR}/build"
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
                        "-DCMAKE_CXX_FLAGS=${CONSUMER_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CONSUMER_FLAGS}"
                RESULT_VARIABLE result)
if(NOT result EQUAL 0)
    message(FATAL_ERROR "configuring the consumer failed: ${result}")
endif()
# The consumer found the OMPL stplan was built against (OMPL_DIR), not another one on its search path.
load_cache("${WORK_DIR}/build" READ_WITH_PREFIX consumer_ ompl_DIR)
if(NOT consumer_ompl_DIR STREQUAL OMPL_DIR)
    message(FATAL_ERROR "the consumer found OMPL in ${consumer_ompl_DIR}, stplan was built against ${OMPL_DIR}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK_DIR}/build" -j2 RESULT_VARIABLE result)
if(NOT result EQUAL 0)
    message(FATAL_ERROR "building the consumer failed: ${result}")
endif()
execute_process(COMMAND "${WORK_DIR}/build/consumer" RESULT_VARIABLE result OUTPUT_VARIABLE output)
message(STATUS "consumer printed: ${output}")
if(NOT result EQUAL 0 OR NOT output MATCHES "exact solution")
    message(FATAL_ERROR "the consumer did not plan: ${result} ${output}")
endif()

# The installed tool starts and finds its libraries from the prefix alone (no build tree on the library path).
execute_process(COMMAND "${WORK_DIR}/prefix/bin/stplan" planners RESULT_VARIABLE result OUTPUT_VARIABLE output
                ERROR_VARIABLE errors)
if(NOT result EQUAL 0 OR NOT output MATCHES "ST-FE")
    message(FATAL_ERROR "the installed stplan did not run: ${result} ${errors}")
endif()
message(STATUS "installed stplan planners listed: ${output}")
