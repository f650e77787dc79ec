#include "stplan/planners/PlannerRegistry.h"

#include <memory>

#include "stplan/planners/frontend/StateTimeAStar.h"
#include "stplan/planners/reactive/DynamicChannelPlanner.h"
#include "stplan/planners/reactive/VelocityObstaclePlanner.h"
#include "stplan/planners/reactive/WaitAndGoPlanner.h"
#include "stplan/planners/reference/SafeIntervalPlanner.h"
#include "stplan/planners/reference/SpaceTimeRRTstar.h"
#include "stplan/planners/reference/StraightLinePlanner.h"
#include "stplan/planners/wrappers/OmplPlanners.h"
#include "stplan/planners/wrappers/OptimizingPlanner.h"
#include "stplan/world/Exception.h"

namespace stplan::planners
{
namespace
{
/** The allocator of a planner whose constructor takes the space information alone. */
template <class PlannerType>
ompl::base::PlannerPtr allocate(const ompl::base::SpaceInformationPtr &si)
{
    return std::make_shared<PlannerType>(si);
}
}  // namespace

PlannerRegistry PlannerRegistry::withDefaults()
{
    PlannerRegistry registry;
    registry.add("Straight", allocate<StraightLinePlanner>,
                 "straight motion to the goal at full speed; fails when it is predicted to collide");
    registry.add("ST-FE", allocate<StateTimeAStar>, "the paper's front end: state-time A* over timed Delaunay graphs");
    registry.add("WG", allocate<WaitAndGoPlanner>,
                 "wait-and-go: straight for the goal, stop while the straight motion is predicted to collide");
    registry.add(
        "VO", allocate<VelocityObstaclePlanner>,
        "velocity obstacles (Fiorini and Shiller 1998): closest admissible velocity outside every time-horizon VO");
    registry.add("DC", allocate<DynamicChannelPlanner>,
                 "dynamic channels (Cao, Trautman and Iba 2019): Delaunay channel with timed gates, then VO following");
    registry.add("SIPP", allocate<SafeIntervalPlanner>,
                 "safe interval path planning (Phillips and Likhachev 2011): earliest arrival on a position lattice, "
                 "waiting within each point's safe intervals");
    registry.add("STRRTstar", allocate<SpaceTimeRRTstar>,
                 "ST-RRT* (Grothe et al. 2022): bidirectional space-time RRT* with a growing time bound, minimizing "
                 "the arrival time");
    OmplPlanners::addTo(registry);
    // Keep this last: every planner above gets its X+TESDF variant, and ST = ST-FE+TESDF.
    registry.addOptimizedVariants();
    return registry;
}

void PlannerRegistry::addOptimizedVariants()
{
    const std::vector<std::string> bases = order_;
    for (const std::string &name : bases)
    {
        const std::string variant = name + "+TESDF";
        if (variants_.count(name) != 0 || contains(variant))
            continue;
        const Allocator inner = entries_.at(name).allocator;
        add(
            variant,
            [inner, variant](const ompl::base::SpaceInformationPtr &si)
            { return std::make_shared<OptimizingPlanner>(si, inner(si), variant); },
            entries_.at(name).description + "; then the Timed-ESDF back end");
        variants_.insert(variant);
    }
    if (contains("ST-FE") && !contains("ST"))
    {
        const Allocator inner = entries_.at("ST-FE").allocator;
        add(
            "ST",
            [inner](const ompl::base::SpaceInformationPtr &si)
            { return std::make_shared<OptimizingPlanner>(si, inner(si), "ST"); },
            "the paper's planner: ST-FE, then the Timed-ESDF back end (same as ST-FE+TESDF)");
        variants_.insert("ST");
    }
}

void PlannerRegistry::add(const std::string &name, Allocator allocator, const std::string &description)
{
    if (name.empty() || !allocator)
        throw world::Exception("PlannerRegistry: a planner needs a name and an allocator");
    if (contains(name))
        throw world::Exception("PlannerRegistry: the name " + name + " is already registered");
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
        throw world::UnknownNameError("planner", name, order_);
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
        throw world::UnknownNameError("planner", name, order_);
    return it->second.description;
}
}  // namespace stplan::planners
