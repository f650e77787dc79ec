#include "ConfiguredPlanner.h"

#include <exception>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "TextValues.h"

#include "stplan/world/Exception.h"

namespace stplan::benchmarks::detail
{
namespace
{
/** text as a finite number, or nothing. */
std::optional<double> finiteNumber(const std::string &text)
{
    try
    {
        return parseNumber(text, "");
    }
    catch (const world::InputError &)
    {
        return std::nullopt;
    }
}

/** The bounds of a numeric range suggestion as OMPL's declareParam writes it ("first:last" or
    "first:step:last"), or nothing for any other (an enumeration "a,b,c", a bool "0,1", none). */
std::optional<std::pair<double, double>> numericRange(const std::string &suggestion)
{
    const std::vector<std::string> parts = splitFields(suggestion, ':');
    if (parts.size() != 2 && parts.size() != 3)
        return std::nullopt;
    const std::optional<double> first = finiteNumber(parts.front());
    const std::optional<double> last = finiteNumber(parts.back());
    if (!first || !last || *first > *last)
        return std::nullopt;
    return std::make_pair(*first, *last);
}

/** Throws stplan::world::InputError naming the option when value is a number outside the range the parameter declares
    (OMPL's setters do not check their declared ranges: RRT*'s range accepted -1). */
void requireInDeclaredRange(const ompl::base::GenericParam &param, const std::string &value, const std::string &option)
{
    const auto range = numericRange(param.getRangeSuggestion());
    const std::optional<double> number = finiteNumber(value);
    if (range && number && (*number < range->first || *number > range->second))
        throw world::InputError(option + ": must be in [" + numberText(range->first) + ", " + numberText(range->second) +
                         "], the range the planner declares");
}
}  // namespace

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
        requireInDeclaredRange(*planner->params().getParam(name), value, option);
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
