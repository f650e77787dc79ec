# ctest PythonImportInstalled: installs the build tree into a scratch prefix and imports the module from there with
# PYTHONPATH alone (no build tree, no LD_LIBRARY_PATH, no STPLAN_DATA_DIR). The module must find the stplan
# libraries of the prefix through its RPATH and the ETH/UCY sequences in the prefix's share/stplan, and plan.
# Arguments: BINARY_DIR (the build tree), WORK_DIR (scratch), PYTHON (the interpreter), PYTHON_DIR (the module's
# folder relative to the prefix, STPLAN_PYTHON_INSTALL_DIR).
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BINARY_DIR}" --prefix "${prefix}"
                RESULT_VARIABLE result OUTPUT_QUIET)
if(NOT result EQUAL 0)
    message(FATAL_ERROR "install failed: ${result}")
endif()

set(check [=[
import os, sys
import stplan
prefix = os.path.realpath(sys.argv[1])
module = os.path.realpath(stplan.__file__)
assert module.startswith(prefix + os.sep), "imported " + module + ", not the module in " + prefix
# Every stplan library in the process comes from the prefix.
with open("/proc/self/maps") as maps:
    libraries = {line.split()[-1] for line in maps if "libstplan" in line}
assert libraries, "no stplan library loaded"
outside = [path for path in libraries if not os.path.realpath(path).startswith(prefix + os.sep)]
assert not outside, "libraries from outside the prefix: " + ", ".join(sorted(outside))
# One OMPL, the one the module was built against: a second one would be a consumer mixing two.
with open("/proc/self/maps") as maps:
    ompl = {os.path.realpath(line.split()[-1]) for line in maps if "/libompl.so" in line}
assert len(ompl) == 1, "OMPL libraries loaded: " + ", ".join(sorted(ompl))
data = os.path.realpath(stplan.data_directory())
assert data.startswith(prefix + os.sep), "sequences read from " + data + ", not from the prefix"
assert stplan.load_scenario("students003").tracks.shape[0] > 0
plan = stplan.plan("sim", "ST", time_limit=2.0)
assert plan.status == "exact", plan
print("installed stplan", stplan.__version__, "imported from", module, "planned", plan)
]=])
# The environment of the test, less what could point the module elsewhere.
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH --unset=STPLAN_DATA_DIR
                        --unset=PYTHONHOME "PYTHONPATH=${prefix}/${PYTHON_DIR}"
                        "${PYTHON}" -c "${check}" "${prefix}"
                WORKING_DIRECTORY "${WORK_DIR}"
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE errors)
message(STATUS "${output}")
if(NOT result EQUAL 0)
    message(FATAL_ERROR "importing the installed module failed (${result}):\n${errors}")
endif()
