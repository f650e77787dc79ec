// The Python module stplan: its errors, the planner registry, and the parts defined in the other files.

#include <ompl/util/Console.h>
#include <pybind11/stl.h>

#include <exception>
#include <vector>

#include "Bindings.h"
#include "Conversions.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/world/Exception.h"

#ifndef STPLAN_VERSION
#define STPLAN_VERSION "unknown"
#endif

namespace stplan::python
{
namespace
{
/** A library message as Python shows it, without the command line's flags: "--set time_limit: ..." reads
    "time_limit: ..." (the setting, as the libraries word it), "--scenario X: ..." reads "scenario X: ...". */
std::string pythonMessage(const std::string &message)
{
    for (const std::string flag : {"--set ", "--"})
        if (message.rfind(flag, 0) == 0)
            return message.substr(flag.size());
    return message;
}

/** stplan::world::InputError (bad input: an unknown name, a setting out of range, a malformed file) and
   stplan::world::Exception (a bad configuration) become ValueError with the library's one-line message; OMPL's own
   errors stay RuntimeError (pybind11's default for std::exception). */
void translateErrors(std::exception_ptr error)
{
    try
    {
        if (error)
            std::rethrow_exception(error);
    }
    catch (const stplan::world::Exception &e)
    {
        PyErr_SetString(PyExc_ValueError, pythonMessage(e.what()).c_str());
    }
}

py::object plannerNames(bool describe)
{
    const auto registry = planners::PlannerRegistry::withDefaults();
    if (!describe)
        return py::cast(registry.names());
    py::dict descriptions;
    for (const auto &name : registry.names())
        descriptions[py::str(name)] = registry.description(name);
    const py::object result = descriptions;
    return result;
}

py::dict plannerParameters(const std::string &name)
{
    const auto registry = planners::PlannerRegistry::withDefaults();
    const ext::StateTimeSetup setup(world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}),
                                    world::RobotLimits());
    const ompl::base::PlannerPtr planner = registry.create(name, setup.getSpaceInformation());
    std::vector<std::string> names;
    std::vector<std::string> values;
    planner->params().getParamNames(names);
    planner->params().getParamValues(values);
    py::dict parameters;
    for (std::size_t i = 0; i < names.size() && i < values.size(); ++i)
        parameters[py::str(names[i])] = values[i];
    return parameters;
}

/** The names a parameter list gives in a message: "a, b, c", or "none". */
std::string joinedNames(const std::vector<std::string> &names)
{
    std::string text;
    for (const auto &name : names)
        text += (text.empty() ? "" : ", ") + name;
    return text.empty() ? "none" : text;
}
}  // namespace

void setPlannerParameters(ompl::base::Planner &planner, const std::string &plannerName,
                          const std::map<std::string, std::string> &parameters)
{
    for (const auto &[name, value] : parameters)
    {
        if (!planner.params().hasParam(name))
        {
            std::vector<std::string> known;
            planner.params().getParamNames(known);
            throw world::InputError(plannerName + " has no parameter '" + name +
                                    "' (its parameters: " + joinedNames(known) + ")");
        }
        const std::string setting = plannerName + " parameter " + name + "=" + value;
        try
        {
            if (!planner.params().setParam(name, value))
                throw world::InputError(setting + ": not a valid value");
        }
        catch (const world::InputError &)
        {
            throw;
        }
        catch (const std::exception &e)
        {
            throw world::InputError(setting + ": " + e.what());
        }
    }
}

ompl::base::PlannerPtr createPlanner(const planners::PlannerRegistry &registry, const std::string &plannerName,
                                     const ompl::base::SpaceInformationPtr &si,
                                     const std::map<std::string, std::string> &parameters)
{
    ompl::base::PlannerPtr planner = registry.create(plannerName, si);
    setPlannerParameters(*planner, plannerName, parameters);
    return planner;
}
}  // namespace stplan::python

PYBIND11_MODULE(stplan, module)
{
    namespace py = pybind11;
    using namespace stplan::python;
    module.doc() =
        "stplan: state-time motion planning among moving obstacles, on OMPL.\n\n"
        "Scenarios by name or path (load_scenario) or from numpy arrays (scenario_from_arrays), one planning query\n"
        "with any registered planner (plan), and the closed-loop evaluation of `stplan eval` (evaluate). Bad input\n"
        "raises ValueError with the library's one-line message. Planning and evaluation release the GIL.";
    module.attr("__version__") = STPLAN_VERSION;
    // As the command-line tool: OMPL's warnings and errors, not its progress messages.
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    py::register_exception_translator(&translateErrors);

    module.def("planners", &plannerNames, py::arg("describe") = false,
               "The registered planner names, in registry order (as `stplan planners`).\n\n"
               "With describe=True, a dict of name -> one-line description (`stplan planners --describe`).");
    module.def("planner_parameters", &plannerParameters, py::arg("name"),
               "The parameters the named planner declares, as a dict of name -> default value (text).\n\n"
               "These are the keys of plan(parameters=...) and of evaluate(settings={'planner.NAME': ...}).\n"
               "Raises ValueError for an unknown planner.");
    module.def("scenario_names", &stplan::scenarios::ScenarioCatalog::names,
               "The scenarios known by name: 'sim' and the seven ETH/UCY sequences (paths work too).");
    module.def("data_directory", &dataDirectory,
               "The folder holding eth_ucy/, where the sequences are read from: $STPLAN_DATA_DIR, else the\n"
               "installed share/stplan beside an installed module, else the source tree's data/.");

    defineScenario(module);
    definePlan(module);
    defineEval(module);
}
