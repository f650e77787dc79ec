#pragma once

#include <ompl/base/Planner.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "stplan/ompl_ext/SelfValidatingPlanner.h"

namespace stplan::planners
{
namespace detail
{
struct SliceArchive;
}
OMPL_CLASS_FORWARD(StateTimeAStar);

/** \brief The paper's front end, registered as `ST-FE`: state-time A* over the timed triangle graph (Zhu et al.,
    Section IV, Alg. 1; docs/DESIGN.md Section 4).

    Time is cut into slices t_k = t0 + k d_t over the horizon. Each slice is the Delaunay triangulation of the
    obstacles' constant-velocity predictions plus fixed boundary vertices. A search node is a (face, slice) pair
    holding a state (p, v, t): at most one node per face per slice, which keeps the dual graph sparse. Expanding a
    node in face F places one node for F itself and for each face across an edge of F (PlaceNode): among P headings
    at full speed (vMax on the longer axis; optionally slower speeds too) and Q durations up to max_duration, plus
    waits when allowed, the candidate with the best score (the paper's cos(v', p_rg) + |v'| tau, or the distance to
    the goal gained) whose motion passes the exact motion validator and ends inside that face, moved to its own
    time. The edge cost is NaviCost (or elapsed time), the heuristic the
    distance to the goal. A node from which a straight, exactly checked motion reaches the goal ends the search
    with an exact solution. When a node beyond the horizon is popped, or OPEN runs out, the path to it (or to the
    node nearest the goal) is returned as an approximate solution.

    Every returned segment passes the motion validator. Requires a stplan::spaces::StateTimeSpace, a
    stplan::ext::StateTimeValidityChecker (the planner reads the predicted obstacles from its environment) and a
    stplan::ext::StateTimeGoalRegion.

    @par Degenerate input
    With no obstacles the graph is the boundary polygon's triangles; coincident obstacles share one vertex (the
    validator still checks both); a start on an edge or vertex is located in one of its faces; a start in
    collision returns INVALID_START; a goal that a predicted obstacle occupies is reached once the obstacle has
    moved on, or the search returns a partial path.

    @par External documentation
    H. Zhu, et al., Online State-Time Trajectory Planning Using Timed-ESDF in Highly Dynamic Environments. */
class StateTimeAStar : public ompl::base::Planner, public ext::SelfValidatingPlanner
{
public:
    /** \brief How g accumulates. */
    enum class CostMode
    {
        /** NaviCost from the width w of the gate a step crosses: |p' - p| max(1, 2 - w / d0), d0 = 2 C_s. */
        NAVI_GATE,
        /** The paper's literal NaviCost on the step length d: d if d > d0, else d (2 - d / d0). */
        NAVI_DISTANCE,
        /** NaviCost from a motion's exact least clearance c to the obstacles: d max(1, 2 - c / d0), d0 = 2 C_s (the
            largest safe distance), for every step and for the final direct motion to the goal too; the search ends
            when the cheapest entry in OPEN is a complete path. Prefers clearance wherever it costs less than the
            detour. */
        NAVI_CLEARANCE,
        /** Elapsed time, with the shortest admissible travel time as heuristic. */
        TIME
    };

    /** \brief How PlaceNode ranks the motion primitives. */
    enum class PlacementScore
    {
        /** The paper's cos(v', p_rg) + |v'| tau: a unitless cosine plus the metres moved in any direction. */
        PAPER,
        /** The distance to the goal the motion gains, m; of equal gains the shorter motion first. */
        PROGRESS
    };

    explicit StateTimeAStar(const ompl::base::SpaceInformationPtr &si);
    ~StateTimeAStar() override;

    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
    void getPlannerData(ompl::base::PlannerData &data) const override;
    void clear() override;
    void setup() override;

    /** \brief The longest horizon, s. */
    static constexpr double MAX_HORIZON = 3600.0;
    /** \brief The most slices past the start one (horizon / time_step): each call allocates them all up front. */
    static constexpr int MAX_SLICES = 100000;

    /** \brief Slice spacing d_t, s, in [0.01, 1] and at least horizon / MAX_SLICES. Smaller slices follow the
        obstacles more closely and cost more. Throws stplan::world::Exception naming time_step otherwise. */
    void setTimeStep(double timeStep);
    double getTimeStep() const { return timeStep_; }
    /** \brief Search horizon, s, in (0, MAX_HORIZON] and at most MAX_SLICES time steps: how far ahead the graph
        reaches. Throws stplan::world::Exception naming horizon otherwise; solve() returns ABORT for values out of these
        bounds. */
    void setHorizon(double horizon);
    double getHorizon() const { return horizon_; }
    /** \brief P, the number of headings tried per placement, 4..360. */
    void setHeadings(int headings);
    int getHeadings() const { return headings_; }
    /** \brief Q, the number of durations tried per placement (max_duration k / Q, k = 1..Q), 1..100. */
    void setDurations(int durations);
    int getDurations() const { return durations_; }
    /** \brief The longest motion of one placement, s, positive. */
    void setMaxDuration(double maxDuration);
    double getMaxDuration() const { return maxDuration_; }
    /** \brief "navi_gate" (default), "navi_distance", "navi_clearance" or "time". */
    void setCostMode(const std::string &mode);
    std::string getCostMode() const;
    CostMode getCostModeValue() const { return costMode_; }
    /** \brief Whether a placement may wait (zero velocity) or side-step (a heading perpendicular to the start-goal
        line or turning back). Without it, every motion must make progress along the start-goal line. */
    void setAllowWait(bool allow);
    bool getAllowWait() const { return allowWait_; }

    /** \brief "progress" (default) or "paper" (placement_score): how the primitives are ranked. */
    void setPlacementScore(const std::string &score);
    std::string getPlacementScore() const;
    /** \brief Cost per second of every step, m/s, in [0, 100] (time_weight), added to NaviCost (not to the TIME
        mode); the heuristic adds it times the shortest admissible travel time. The default is 1.8; 0 is the paper's
        cost, under which a wait is free. */
    void setTimeWeight(double weight);
    double getTimeWeight() const { return timeWeight_; }
    /** \brief Speeds per heading, 1..10 (speeds): full speed times k / speeds, k = speeds..1; 1 is full speed only. */
    void setSpeeds(int speeds);
    int getSpeeds() const { return speeds_; }
    /** \brief "point" (default): GoalReached needs a clear straight motion to the goal itself; "disc": when that is
        blocked, one to the disc of half the goal tolerance around the goal is enough (goal_reach). */
    void setGoalReach(const std::string &reach);
    std::string getGoalReach() const;

    /** \brief w in f = g + w h, in [1, 5] (heuristic_weight): 1 is A*; above 1 the search is weighted A*,
        greedier towards the goal, and its path costs at most w times the cheapest. The default is 1.5 (why:
        docs/DESIGN.md 4.5). */
    void setHeuristicWeight(double weight);
    double getHeuristicWeight() const { return heuristicWeight_; }

    /** \brief Whether a call may move its slices from the last call's slices of the same times (reuse_slices, on
        by default): where no slice of its own is near, a slice is repaired from the earlier one instead of being
        triangulated anew. The triangulations, and so the search, are the same either way; only the time differs.
        The kept slices survive clear(), like a warm start. */
    void setReuseSlices(bool reuse);
    bool getReuseSlices() const { return reuseSlices_; }

    /** \brief How many slices the last solve built, and how many of those were moved from a slice of its own or of
        the last call rather than triangulated anew (for benchmarks and tests). */
    int getBuiltSliceCount() const { return builtSlices_; }
    int getMovedSliceCount() const { return movedSlices_; }

    /** \brief Nodes created by the last solve (for benchmarks and tests). */
    std::size_t getNodeCount() const;

private:
    struct Search;
    std::unique_ptr<Search> search_;
    /** The last call's slices (reuse_slices). */
    std::unique_ptr<detail::SliceArchive> sliceArchive_;
    bool reuseSlices_{true};
    int builtSlices_{0};
    int movedSlices_{0};

    double timeStep_{0.1};
    double horizon_{5.0};
    int headings_{16};
    int durations_{10};
    double maxDuration_{1.0};
    CostMode costMode_{CostMode::NAVI_GATE};
    bool allowWait_{true};
    PlacementScore placementScore_{PlacementScore::PROGRESS};
    int speeds_{1};
    double timeWeight_{1.8};
    bool goalReachDisc_{false};
    double heuristicWeight_{1.5};
};
}  // namespace stplan::planners
