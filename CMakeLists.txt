cmake_minimum_required(VERSION 3.21)
project(stplan VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "State-time motion planning among moving obstacles, built on OMPL")

include(FeatureSummary)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Shared libraries keep CGAL and yaml-cpp private: a consumer links stplan::stplan and needs neither.
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# Installed binaries also find the libraries they link outside the system folders (an OMPL given by
# -DCMAKE_PREFIX_PATH, say) where they were at build time.
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STPLAN_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(STPLAN_BUILD_BENCHMARKS "Build the stplan tool and the Google Benchmark targets" ${PROJECT_IS_TOP_LEVEL})
option(STPLAN_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
add_feature_info(tests STPLAN_BUILD_TESTS "GoogleTest suite under ctest")
add_feature_info(benchmarks STPLAN_BUILD_BENCHMARKS "stplan command-line tool and micro-benchmarks")

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(StplanDependencies)
include(StplanSanitizers)
include(StplanLibrary)

# Warnings for our own targets only.
add_library(stplan_warnings INTERFACE)
target_compile_options(stplan_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${STPLAN_WARNINGS_AS_ERRORS}>:-Werror>)

# Where the shipped ETH/UCY sequences live, for the tool and the tests of a build tree.
set(STPLAN_DATA_DIR "${PROJECT_SOURCE_DIR}/data")

add_subdirectory(world)
add_subdirectory(spaces)
add_subdirectory(ompl_ext)
add_subdirectory(optimization)
add_subdirectory(planners)
add_subdirectory(scenarios)

# Umbrella target for downstream users: find_package(stplan) + stplan::stplan (the planning libraries).
# The scenario sources are a target of their own, stplan::scenarios, for programs that load the datasets.
add_library(stplan_all INTERFACE)
add_library(stplan::stplan ALIAS stplan_all)
target_link_libraries(stplan_all INTERFACE stplan::world stplan::spaces stplan::ompl_ext stplan::optimization stplan::planners)
set_target_properties(stplan_all PROPERTIES EXPORT_NAME stplan)

if(STPLAN_BUILD_BENCHMARKS)
    add_subdirectory(benchmarks)
endif()

if(STPLAN_FUZZ AND NOT STPLAN_BUILD_TESTS)
    add_subdirectory(tests/fuzz)
endif()

if(STPLAN_BUILD_TESTS)
    enable_testing()
    include(GoogleTest)
    add_subdirectory(tests)
endif()

# The Python module `stplan` (python/, pybind11), for Debian's /usr/bin/python3 unless -DPython3_EXECUTABLE says
# otherwise: on by default when pybind11 (pybind11-dev) is found, in a build with the stplan tool's libraries and
# without the sanitizers (an instrumented module would need their runtime preloaded into python3).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the stplan module is built for")
endif()
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
set(STPLAN_PYTHON_DEFAULT OFF)
if(pybind11_FOUND AND Python3_FOUND AND STPLAN_BUILD_BENCHMARKS AND NOT STPLAN_SANITIZE AND NOT STPLAN_FUZZ)
    set(STPLAN_PYTHON_DEFAULT ON)
endif()
option(STPLAN_BUILD_PYTHON "Build the Python module stplan (python/, pybind11)" ${STPLAN_PYTHON_DEFAULT})
add_feature_info(python STPLAN_BUILD_PYTHON "Python module stplan (pybind11)")
if(STPLAN_BUILD_PYTHON)
    add_subdirectory(python)
    message(STATUS "stplan: the Python module is built for ${Python3_EXECUTABLE}: run it and scripts/ with that "
                   "interpreter")
endif()

# ---- install and export ----
install(TARGETS stplan_all stplan_world stplan_spaces stplan_ompl_ext stplan_optimization stplan_planners stplan_scenarios
        EXPORT stplanTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(folder world spaces ompl_ext optimization planners scenarios)
    install(DIRECTORY ${folder}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(DIRECTORY data/eth_ucy DESTINATION ${CMAKE_INSTALL_DATADIR}/stplan)
set(STPLAN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/stplan)
install(EXPORT stplanTargets NAMESPACE stplan:: DESTINATION ${STPLAN_CMAKE_DIR})
configure_package_config_file(cmake/stplanConfig.cmake.in ${PROJECT_BINARY_DIR}/stplanConfig.cmake
                              INSTALL_DESTINATION ${STPLAN_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/stplanConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/stplanConfig.cmake ${PROJECT_BINARY_DIR}/stplanConfigVersion.cmake
              cmake/StplanOmplTarget.cmake
        DESTINATION ${STPLAN_CMAKE_DIR})

feature_summary(WHAT ALL)
