#include "stplan/planners/PlannerRegistry.h"

#include <memory>

#include "stplan/planners/StateTimeAStar.h"
#include "stplan/planners/StraightLinePlanner.h"
#include "stplan/spaces/Exception.h"

namespace stplan::planners
{
PlannerRegistry PlannerRegistry::withDefaults()
{
    PlannerRegistry registry;
    registry.add(
        "Straight", [](const ompl::base::SpaceInformationPtr &si) { return std::make_shared<StraightLinePlanner>(si); },
        "straight motion to the goal at full speed; fails when it is predicted to collide");
    registry.add(
        "ST-FE", [](const ompl::base::SpaceInformationPtr &si) { return std::make_shared<StateTimeAStar>(si); },
        "the paper's front end: state-time A* over timed Delaunay graphs");
    return registry;
}

void PlannerRegistry::add(const std::string &name, Allocator allocator, const std::string &description)
{
    if (name.empty() || !allocator)
        throw Exception("PlannerRegistry: a planner needs a name and an allocator");
    if (contains(name))
        throw Exception("PlannerRegistry: the name " + name + " is already registered");
    order_.push_back(name);
    entries_.emplace(name, Entry{std::move(allocator), description});
}

bool PlannerRegistry::contains(const std::string &name) const
{
    return entries_.count(name) != 0;
}

ompl::base::PlannerPtr PlannerRegistry::create(const std::string &name, const ompl::base::SpaceInformationPtr &si) const
{
    const auto it = entries_.find(name);
    if (it == entries_.end())
    {
        std::string known;
        for (const auto &n : order_)
            known += (known.empty() ? "" : ", ") + n;
        throw InputError("--planner " + name + ": unknown planner (known: " + known + ")");
    }
    return it->second.allocator(si);
}

std::vector<std::string> PlannerRegistry::names() const
{
    return order_;
}

const std::string &PlannerRegistry::description(const std::string &name) const
{
    const auto it = entries_.find(name);
    if (it == entries_.end())
        throw InputError("--planner " + name + ": unknown planner");
    return it->second.description;
}
}  // namespace stplan::planners
