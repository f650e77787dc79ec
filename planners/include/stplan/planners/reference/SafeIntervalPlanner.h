#pragma once

#include <ompl/base/Planner.h>

#include <memory>
#include <string>

#include "stplan/ompl_ext/SelfValidatingPlanner.h"

namespace stplan::planners
{
OMPL_CLASS_FORWARD(SafeIntervalPlanner);

/** \brief Safe Interval Path Planning, registered as `SIPP` (and `SIPP+TESDF` with the back end): A* over
    (lattice position, safe interval) pairs instead of (position, time step) pairs, with waiting, earliest arrival
    first (Phillips and Likhachev, ICRA 2011).

    The lattice is the square grid of spacing `resolution` through the start position, clipped to the workspace,
    with 4, 8 or 16 neighbours (`connectivity`), plus the goal position itself, which the cells within one spacing
    of it (Chebyshev) connect to. Every move runs at the fastest speed the per-axis limit allows (vMax on the longer
    axis), so on an 8-connected lattice the free-space time to any cell is the shortest possible. Each lattice
    point's safe intervals are computed in closed form from the predicted discs (safeIntervals()); a move from a
    point may leave at any time of its interval: the earliest departure whose arrival falls in a safe interval of the
    next point is tried first with the exact motion validator, then later ones at `departure_step` spacing until the
    interval ends. At most 10000 departures are tried per (move, safe interval): over a longer stretch the spacing
    widens to its length / 10000 (a 1 h horizon at 1 ms would otherwise be 3.6e6 checks per blocked move), and the
    termination condition is looked at every 64 departures as well as every 16 expansions. The search keeps the earliest arrival per (point, interval), expands by arrival time plus the
    shortest admissible travel time to the goal (times `heuristic_weight`), and so returns the earliest arrival on
    its lattice of positions and departure times when the weight is 1.

    It ends with an exact solution when the goal position (or, with goal_reach = "disc", a point within the goal
    threshold) is reached; with an approximate one, the path to the first node beyond `horizon`, or to the node
    nearest the goal when the search runs out of nodes or time. Every reported segment, waits included, has passed
    the motion validator. Requires a stplan::spaces::StateTimeSpace, a stplan::ext::StateTimeValidityChecker (the
    predicted obstacles are read from its environment) and a stplan::ext::StateTimeGoalRegion.

    @par External documentation
    M. Phillips and M. Likhachev, SIPP: Safe Interval Path Planning for Dynamic Environments, ICRA 2011. */
class SafeIntervalPlanner : public ompl::base::Planner, public ext::SelfValidatingPlanner
{
public:
    explicit SafeIntervalPlanner(const ompl::base::SpaceInformationPtr &si);
    ~SafeIntervalPlanner() override;

    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
    void getPlannerData(ompl::base::PlannerData &data) const override;
    void clear() override;
    void setup() override;

    /** \brief Lattice spacing, m, in [0.01, 1] (resolution). */
    void setResolution(double resolution);
    double getResolution() const { return resolution_; }
    /** \brief Neighbours per lattice point: 4 (axes), 8 (and diagonals) or 16 (and the knight's moves). */
    void setConnectivity(int connectivity);
    int getConnectivity() const { return connectivity_; }
    /** \brief How far ahead the search reaches, s, in [0, 3600] (horizon); 0, the default, is up to the end of the
        state space's time window (in the closed loop, the eval's horizon setting). */
    void setHorizon(double horizon);
    double getHorizon() const { return horizon_; }
    /** \brief Spacing of the departure times tried when the earliest is blocked, s, in [0.001, 1]
        (departure_step); wider where it would give more than 10000 departures for one move and safe interval. */
    void setDepartureStep(double step);
    double getDepartureStep() const { return departureStep_; }
    /** \brief w in f = g + w h, in [1, 5] (heuristic_weight); 1 gives the earliest arrival. */
    void setHeuristicWeight(double weight);
    double getHeuristicWeight() const { return heuristicWeight_; }
    /** \brief "point" (default): the path ends at the goal position; "disc": at any lattice point within the goal
        threshold, or at the goal position (goal_reach). */
    void setGoalReach(const std::string &reach);
    std::string getGoalReach() const;

    /** \brief Search nodes (point, interval, arrival) the last solve created, and lattice points whose safe
        intervals it computed (for benchmarks and tests). */
    std::size_t getNodeCount() const;
    std::size_t getPointCount() const;
    /** \brief Motions the last solve checked with the motion validator. */
    std::size_t getCheckedMotionCount() const;

private:
    struct Search;
    std::unique_ptr<Search> search_;

    double resolution_{0.1};
    int connectivity_{8};
    double horizon_{0.0};
    double departureStep_{0.05};
    double heuristicWeight_{1.0};
    bool goalReachDisc_{false};
};
}  // namespace stplan::planners
