# The Python module `stplan` (pybind11): scenarios by name or from numpy arrays, one planning query with any
# registered planner, and the closed-loop evaluation of `stplan eval`, returned as Python objects (the README's
# "Python" section). The top-level CMakeLists.txt adds this folder when STPLAN_BUILD_PYTHON is on, which it is by
# default when pybind11 (Debian's pybind11-dev) is found and the stplan tool's libraries are built.
if(NOT STPLAN_BUILD_BENCHMARKS)
    message(FATAL_ERROR "STPLAN_BUILD_PYTHON needs STPLAN_BUILD_BENCHMARKS (the module runs the closed loop of "
                        "libstplan_benchmarks)")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

# Where `cmake --install` puts the module, relative to the prefix: PYTHONPATH=PREFIX/${STPLAN_PYTHON_INSTALL_DIR}.
set(STPLAN_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages"
    CACHE STRING "Folder of the installed Python module, relative to the install prefix")

# NO_EXTRAS: no link-time optimization (slow to build, and no gain across the calls into the stplan libraries).
pybind11_add_module(stplan_python MODULE NO_EXTRAS
    src/Module.cpp
    src/Conversions.cpp
    src/ScenarioBindings.cpp
    src/PlanBindings.cpp
    src/EvalBindings.cpp
)
# The module is named stplan (import stplan); the target name `stplan` is the command-line tool's.
set_target_properties(stplan_python PROPERTIES OUTPUT_NAME stplan)
target_link_libraries(stplan_python PRIVATE stplan::benchmarks stplan::planners stplan::scenarios stplan_warnings)

# The installed module finds the libraries in PREFIX/${CMAKE_INSTALL_LIBDIR} through its RPATH, and the ETH/UCY
# sequences in PREFIX/${CMAKE_INSTALL_DATADIR}/stplan, both relative to its own folder; the module of the build
# tree reads the source tree's data/.
file(RELATIVE_PATH STPLAN_PYTHON_TO_LIB "/prefix/${STPLAN_PYTHON_INSTALL_DIR}" "/prefix/${CMAKE_INSTALL_LIBDIR}")
file(RELATIVE_PATH STPLAN_PYTHON_TO_DATA "/prefix/${STPLAN_PYTHON_INSTALL_DIR}"
     "/prefix/${CMAKE_INSTALL_DATADIR}/stplan")
set_target_properties(stplan_python PROPERTIES INSTALL_RPATH "$ORIGIN/${STPLAN_PYTHON_TO_LIB}")
target_compile_definitions(stplan_python PRIVATE
    STPLAN_VERSION="${PROJECT_VERSION}"
    STPLAN_DATA_DIR="${STPLAN_DATA_DIR}"
    STPLAN_PYTHON_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}"
    STPLAN_PYTHON_TO_DATA="${STPLAN_PYTHON_TO_DATA}")
install(TARGETS stplan_python LIBRARY DESTINATION ${STPLAN_PYTHON_INSTALL_DIR})

if(STPLAN_BUILD_TESTS)
    # The unittest suite against the module of this build tree; it runs `stplan eval` to compare with.
    add_test(NAME PythonModule
             COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=$<TARGET_FILE_DIR:stplan_python> STPLAN_CLI=$<TARGET_FILE:stplan>
                     STPLAN_TEST_RESOURCES_DIR=${PROJECT_SOURCE_DIR}/tests/resources
                     ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_stplan.py -v)
    set_tests_properties(PythonModule PROPERTIES TIMEOUT 300)
    # `import stplan` from the build tree, with PYTHONPATH alone.
    add_test(NAME PythonImportBuildTree
             COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=$<TARGET_FILE_DIR:stplan_python>
                     ${Python3_EXECUTABLE} -c "import stplan; print(stplan.__file__, len(stplan.planners()), 'planners')")
    set_tests_properties(PythonImportBuildTree PROPERTIES PASS_REGULAR_EXPRESSION "planners")
    # `import stplan` from a scratch install prefix (cmake --install), with PYTHONPATH alone: the libraries come
    # from the prefix (its RPATH), and so do the ETH/UCY sequences.
    add_test(NAME PythonImportInstalled
             COMMAND ${CMAKE_COMMAND}
                     -DBINARY_DIR=${PROJECT_BINARY_DIR}
                     -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
                     -DPYTHON=${Python3_EXECUTABLE}
                     -DPYTHON_DIR=${STPLAN_PYTHON_INSTALL_DIR}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/import_installed.cmake)
    set_tests_properties(PythonImportInstalled PROPERTIES TIMEOUT 300)
endif()
