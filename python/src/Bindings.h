#pragma once

// The parts of the module, one file each: Module.cpp (the module, its errors and the planner list),
// ScenarioBindings.cpp (stplan.Scenario, load_scenario, scenario_from_arrays), PlanBindings.cpp (stplan.plan and
// stplan.Plan) and EvalBindings.cpp (stplan.evaluate). Each adds its names to the module with its define function.

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>
#include <pybind11/pybind11.h>

#include <map>
#include <optional>
#include <string>

#include "stplan/planners/PlannerRegistry.h"
#include "stplan/scenarios/Scenario.h"

namespace stplan::python
{
namespace py = pybind11;

void defineScenario(py::module_ &module);
void definePlan(py::module_ &module);
void defineEval(py::module_ &module);

/** \brief The scenario a Python argument names: a stplan.Scenario as it is, or a name or path, loaded with the
    scenario's defaults (seed 1) into holder, which keeps it alive; the result refers to the argument or to holder.
    Throws stplan::world::InputError for anything else. */
const scenarios::Scenario &scenarioArgument(const py::handle &value, std::optional<scenarios::Scenario> &holder);

/** \brief Sets the planner's parameters by name through its declareParam table. Throws stplan::world::InputError naming
    the planner: "ST has no parameter 'x' (its parameters: ...)" for one it does not declare, "ST parameter
    time_step=5: ..." for a value it rejects. */
void setPlannerParameters(ompl::base::Planner &planner, const std::string &plannerName,
                          const std::map<std::string, std::string> &parameters);

/** \brief The named planner from the registry on si, with the parameters set (setPlannerParameters); throws
    stplan::world::UnknownNameError for a name the registry does not hold. */
ompl::base::PlannerPtr createPlanner(const planners::PlannerRegistry &registry, const std::string &plannerName,
                                     const ompl::base::SpaceInformationPtr &si,
                                     const std::map<std::string, std::string> &parameters);
}  // namespace stplan::python
