#include "ConfiguredPlanner.h"

#include <exception>

#include "stplan/world/Exception.h"

namespace stplan::benchmarks::detail
{
ompl::base::PlannerPtr createConfiguredPlanner(const planners::PlannerRegistry &registry,
                                               const std::string &plannerName,
                                               const ompl::base::SpaceInformationPtr &si,
                                               const std::map<std::string, std::string> &parameters,
                                               UndeclaredParameter undeclared)
{
    ompl::base::PlannerPtr planner = registry.create(plannerName, si);
    for (const auto &[name, value] : parameters)
    {
        const std::string option = "--set planner." + name + "=" + value;
        if (!planner->params().hasParam(name))
        {
            if (undeclared == UndeclaredParameter::REJECT)
                throw world::InputError(option + ": " + plannerName + " has no such parameter");
            continue;
        }
        try
        {
            if (!planner->params().setParam(name, value))
                throw world::InputError(option + ": not a valid value");
        }
        catch (const world::InputError &)
        {
            throw;
        }
        catch (const std::exception &e)
        {
            throw world::InputError(option + ": " + e.what());
        }
    }
    return planner;
}
}  // namespace stplan::benchmarks::detail
