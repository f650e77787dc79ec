#include "stplan/planners/wrappers/OmplPlanners.h"

#include <ompl/config.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/sbl/SBL.h>

#include <memory>

#include "stplan/ompl_ext/ValidatedPlanner.h"

namespace stplan::planners
{
namespace
{
template <class P>
PlannerRegistry::Allocator validated()
{
    return [](const ompl::base::SpaceInformationPtr &si) -> ompl::base::PlannerPtr
    { return std::make_shared<ext::ValidatedPlanner>(si, std::make_shared<P>(si)); };
}

/** OMPL 1.5.2's FMT keeps goalState_ across clear() (it then points into freed memory) and leaves it unset when no
    valid goal state can be sampled, yet gives it to motionCostHeuristic() on every expansion. Reset it before every
    solve; the arrival-time objective answers 0 for a missing state. */
class FreshGoalFMT : public ompl::geometric::FMT
{
public:
    explicit FreshGoalFMT(const ompl::base::SpaceInformationPtr &si) : ompl::geometric::FMT(si)
    {
        goalState_ = nullptr;
    }
    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override
    {
        goalState_ = nullptr;
        return ompl::geometric::FMT::solve(ptc);
    }
    void clear() override
    {
        ompl::geometric::FMT::clear();
        goalState_ = nullptr;
    }
};

/** OMPL 1.5.2's LazyPRM has a defaulted destructor: its roadmap's states are freed by clear() alone, so a LazyPRM
    destroyed after a solve() leaks them (LeakSanitizer: 1,392 states over AllPlannersTest's 50 queries; the closed
    loop makes one planner per trial). Free them when it is destroyed. Its solve() also leaks its one work state
    whenever it throws "Could not find solution path"; that is out of reach here and is the suppression in
    tests/sanitizers/SanitizerDefaults.cpp. */
class RoadmapFreeingLazyPRM : public ompl::geometric::LazyPRM
{
public:
    explicit RoadmapFreeingLazyPRM(const ompl::base::SpaceInformationPtr &si) : ompl::geometric::LazyPRM(si) {}
    ~RoadmapFreeingLazyPRM() override { freeMemory(); }

    RoadmapFreeingLazyPRM(const RoadmapFreeingLazyPRM &) = delete;
    RoadmapFreeingLazyPRM &operator=(const RoadmapFreeingLazyPRM &) = delete;
};

const char *BACKWARD_GOAL_TREE =
    "checks goal-tree motions away from the goal root, the opposite of the path's direction, so goal-side "
    "segments run back in time and are cut off";
}  // namespace

std::vector<OmplPlanners::Entry> OmplPlanners::entries()
{
    return {
        {"RRT", validated<ompl::geometric::RRT>(), "OMPL RRT: one tree from the start", ""},
        {"RRTConnect", validated<ompl::geometric::RRTConnect>(),
         "OMPL RRTConnect: start and goal trees, goal tree checked in the path's direction (its approximate "
         "solutions can be goal-tree branches, which the guard drops)",
         ""},
        {"RRTstar", validated<ompl::geometric::RRTstar>(), "OMPL RRT*, arrival-time objective", ""},
        {"InformedRRTstar", validated<ompl::geometric::InformedRRTstar>(),
         "OMPL Informed RRT*, arrival-time objective with rejection-sampled informed set", ""},
        {"BITstar",
         [](const ompl::base::SpaceInformationPtr &si) -> ompl::base::PlannerPtr
         {
             // OMPL's default BIT* is the k-nearest one, which renames itself (with a warning) unless so named.
             auto planner = std::make_shared<ext::ValidatedPlanner>(
                 si, std::make_shared<ompl::geometric::BITstar>(si, "kBITstar"), "BITstar");
#if OMPL_VERSION_VALUE < 1006000
             // These two count BIT*'s vertex and sample containers, which it rebuilds while it prunes: read from
             // OMPL Benchmark's progress thread they crashed `stplan bench` (SIGSEGV in 4 of 4 one-second runs).
             // OMPL 1.6 dropped them from BIT*'s progress properties.
             planner->hideProgressProperties({"current free states INTEGER", "current graph vertices INTEGER"});
#endif
             return planner;
         },
         "OMPL BIT* (k-nearest, its default), arrival-time objective", ""},
        {"KPIECE1", validated<ompl::geometric::KPIECE1>(), "OMPL KPIECE1 on the space's default projection", ""},
        {"BKPIECE1", validated<ompl::geometric::BKPIECE1>(), "OMPL BKPIECE1 (bidirectional KPIECE)",
         BACKWARD_GOAL_TREE},
        {"EST", validated<ompl::geometric::EST>(), "OMPL EST", ""},
        {"BiEST", validated<ompl::geometric::BiEST>(), "OMPL BiEST (bidirectional EST)", BACKWARD_GOAL_TREE},
        {"SBL", validated<ompl::geometric::SBL>(), "OMPL SBL (bidirectional, lazy)",
         "checks each tree's part of the joined path in the tree's own direction; the goal tree's part runs back "
         "in time and is cut off"},
        {"PRM", validated<ompl::geometric::PRM>(), "OMPL PRM (multi-query roadmap)",
         "undirected roadmap: an edge checked forwards in time is also walked backwards; such segments are cut "
         "off"},
        {"LazyPRM", validated<RoadmapFreeingLazyPRM>(), "OMPL LazyPRM",
         "undirected roadmap with cached edge validity: an edge validated forwards can be reused backwards (such "
         "segments are cut off); edges that run back in time cost +inf both ways yet join roadmap components, and "
         "LazyPRM then throws 'Could not find solution path', so it rarely returns a path"},
        {"FMT", validated<FreshGoalFMT>(),
         "OMPL FMT*: samples num_samples states before it searches, so a short budget may end without a path", ""},
    };
}

void OmplPlanners::addTo(PlannerRegistry &registry)
{
    for (auto &entry : entries())
    {
        std::string description = entry.description;
        if (!entry.caveat.empty())
            description += " [unsuited to forward-only time: " + entry.caveat + "]";
        registry.add(entry.name, std::move(entry.allocator), description);
    }
}
}  // namespace stplan::planners
