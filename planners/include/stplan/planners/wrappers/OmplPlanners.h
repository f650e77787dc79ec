#pragma once

#include <string>
#include <vector>

#include "stplan/planners/PlannerRegistry.h"

namespace stplan::planners
{
/** \brief OMPL's geometric sampling planners on the state-time space, by their OMPL names: RRT, RRTConnect,
    RRTstar, InformedRRTstar, BITstar, KPIECE1, BKPIECE1, EST, BiEST, SBL, PRM, LazyPRM and FMT.

    Each is allocated with OMPL's default parameters and wrapped in a ValidatedPlanner, which gives the problem the
    arrival-time objective (stplan::ext::ArrivalTimeObjective) and re-checks every returned segment with the exact
    motion validator, so no planner can report a motion back in time as valid. Their declareParam parameters (for
    example RRT's `range`, RRTstar's `rewire_factor`, FMT's `num_samples`) are reachable by name, as
    the tools' planner settings set them (params().setParam). They use the goal region's time sampling (bidirectional
    planners root their goal trees at the goal position at sampled arrival times) and run until the termination
    condition unless they stop at their first solution (the non-optimizing ones do).

    Forward-only time breaks an assumption of some of them; they are still registered, and their caveat() says
    what happens (the guard cuts the offending segments, so such a planner returns approximate solutions where it
    would otherwise have returned invalid ones):
    - PRM: undirected roadmap; an edge checked from its earlier to its later state is also walked backwards.
    - LazyPRM: undirected roadmap with cached edge validity; an edge validated forwards can be reused backwards.
      Worse, edges that would run back in time cost +inf in both directions yet still join roadmap components, and
      OMPL 1.5.2's LazyPRM then throws "Could not find solution path" (the guard turns that into no solution).
    - BKPIECE1, BiEST: bidirectional trees that check goal-tree motions away from the goal root, the opposite of
      the way the path drives them, so goal-side segments run back in time.
    - SBL: the same, with lazy checking of the joined path in each tree's own direction.
    RRTConnect checks its goal tree in the path's direction (OMPL 1.5.2) and is fine, except that its approximate
    solution can be a goal-tree branch (the guard drops it). FMT samples a fixed batch (`num_samples`) before it
    searches, so a short budget may end before it has a path; OMPL 1.5.2's FMT also keeps a dangling goal state
    across clear(), which the registered FMT resets before each solve. BIT* is allocated under OMPL's k-nearest
    name (kBITstar) so that it does not rename itself at every setup, and registered as BITstar.

    @par External documentation
    https://ompl.kavrakilab.org/planners.html (the planners and their references) */
class OmplPlanners
{
public:
    struct Entry
    {
        /** The OMPL name, also the registry name. */
        std::string name;
        PlannerRegistry::Allocator allocator;
        /** One line for `stplan planners --describe`. */
        std::string description;
        /** Why forward-only time breaks the planner's assumptions; empty when it does not. */
        std::string caveat;
    };

    /** \brief Every OMPL planner stplan offers, in registration order. */
    static std::vector<Entry> entries();

    /** \brief Registers every entry under its OMPL name; the registry description carries the caveat. */
    static void addTo(PlannerRegistry &registry);
};
}  // namespace stplan::planners
