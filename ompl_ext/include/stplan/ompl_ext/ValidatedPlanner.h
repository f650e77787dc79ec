#pragma once

#include <ompl/base/Planner.h>

#include <cstddef>
#include <string>
#include <vector>

#include "stplan/ompl_ext/SelfValidatingPlanner.h"

namespace stplan::ext
{
OMPL_CLASS_FORWARD(ValidatedPlanner);

/** \brief A decorator that makes any OMPL geometric planner honest on the state-time space: it runs the inner
    planner, then re-checks every segment of every solution the inner planner added with the exact motion validator
    (si->checkMotion), cuts each path at its first rejected segment (the rest becomes an approximate solution, its
    difference the distance left to the goal), drops solutions that do not start at a start state, and rewrites
    each state's velocity to the velocity of the motion that leaves it (the space's convention; sampling planners
    otherwise leave random sampled velocities).

    Why: several OMPL planners assume that a motion valid one way is valid the other way, which forward-only time
    breaks. PRM and LazyPRM keep an undirected roadmap and walk its edges both ways; BKPIECE1, BiEST and SBL check
    their goal trees away from the goal, the opposite of the way the path drives them; RRTConnect's approximate
    solution can be a goal-tree branch that does not even start at the start. Without this guard they would report
    paths that go back in time. StateTimeSetup puts this guard around every planner that does not check its own
    paths (see SelfValidatingPlanner) unless its Options say not to. OmplPlanners lists the caveat of each planner.
    An ompl::Exception thrown by the inner solve() (LazyPRM throws when no finite-cost path joins a connected
    roadmap) is a failed query, not an error: it is logged at debug level and the inner status is replaced by CRASH
    unless a solution remains.

    When nothing valid (beyond the start) is left of what the inner planner returned, or it returned nothing, the
    decorator returns as an approximate solution the best valid branch of the inner planner's exploration graph
    (its PlannerData): the explored state nearest the goal that a chain of edges accepted by the exact validator
    reaches from the start, found breadth first with at most 20000 motion checks. That is what OMPL's tree planners
    report as their approximate solution, made available to every planner (RRTConnect, BiEST, SBL, FMT, BIT* and
    the PRMs return none of their own in many queries), so a closed loop can keep moving.

    It also gives the problem definition the arrival-time objective (ArrivalTimeObjective) when it has
    none, before the inner planner's setup() reads it.

    The decorator takes the inner planner's name, specs (with approximate solutions), parameters (setting one sets
    the inner planner's) and progress properties, so OMPL's Benchmark and the tools' planner settings see the inner
    planner. getPlannerData() adds the property `truncated_segments INTEGER`: how many solution segments the last
    solve() had to cut. */
class ValidatedPlanner : public ompl::base::Planner, public SelfValidatingPlanner
{
public:
    /** \brief Wraps inner, which must share si; throws stplan::world::Exception otherwise. Takes the inner planner's
     * name. */
    ValidatedPlanner(const ompl::base::SpaceInformationPtr &si, ompl::base::PlannerPtr inner);
    /** \brief The same, under another name (OMPL's BIT* renames itself to kBITstar at setup, for one). */
    ValidatedPlanner(const ompl::base::SpaceInformationPtr &si, ompl::base::PlannerPtr inner, const std::string &name);
    ~ValidatedPlanner() override = default;

    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
    void setProblemDefinition(const ompl::base::ProblemDefinitionPtr &pdef) override;
    void setup() override;
    void clear() override;
    void checkValidity() override;
    void getPlannerData(ompl::base::PlannerData &data) const override;

    const ompl::base::PlannerPtr &getInnerPlanner() const { return inner_; }

    /** \brief Stops forwarding the named progress properties of the inner planner (e.g.
        "current graph vertices INTEGER"). OMPL's Benchmark reads progress properties from a thread of its own while
        solve() runs; a property that walks a container the planner rebuilds at the same time (BIT*'s vertex and
        sample counts while it prunes, in OMPL 1.5.2) races and can crash the process. Throws stplan::world::Exception
       for a name the inner planner does not have. */
    void hideProgressProperties(const std::vector<std::string> &names);

    /** \brief Segments rejected (and cut off) in the last solve(). */
    std::size_t getTruncatedSegments() const { return truncatedSegments_; }

private:
    /** Adds the states as a solution (their velocities rewritten); exact if exactCandidate and the last state
        satisfies the goal. Returns whether it was exact. */
    bool addSolution(const std::vector<const ompl::base::State *> &states, bool exactCandidate,
                     const std::string &plannerName);
    /** The explored state nearest the goal that a chain of validator-accepted PlannerData edges reaches from the
        start, and that chain (empty without a start vertex). */
    std::vector<const ompl::base::State *> bestExploredBranch() const;
    /** Whether the state is (the position and time of) one of the problem's start states. */
    bool startsAtAStart(const ompl::base::State *state) const;
    /** Gives pdef_ the arrival-time objective if it has none. */
    void ensureObjective();

    ompl::base::PlannerPtr inner_;
    std::size_t truncatedSegments_{0};
};
}  // namespace stplan::ext
