#pragma once

#include <Eigen/Core>
#include <vector>

#include "stplan/planners/reactive/PolicyPlanner.h"

namespace stplan::planners
{
OMPL_CLASS_FORWARD(DynamicChannelPlanner);

/** \brief Dynamic channels, registered as `DC`: a topological search over the Delaunay triangulation of the
    obstacles with time-dependent gates, then a channel-following local motion.

    1. Triangulate the predicted obstacle positions at the start time t0 plus fixed vertices around the workspace
       (CGAL Delaunay_triangulation_2, the front end's private TriangleSlice), so every position lies in a face.
    2. Gates are the triangle edges. A gate between obstacles a and b, moving at constant velocities, is passable
       while |dp + dv t| >= w_min, with dp = p_b - p_a, dv = v_b - v_a and w_min = r_a + r_b + 2 gate_margin (r the
       safe distances): its switch times are the roots of |dv|^2 t^2 + 2 (dp . dv) t + |dp|^2 - w_min^2 = 0
       (GateSchedule). A gate with a workspace vertex is passable while the part of it inside the workspace leaves
       room for the robot (checked directly at the crossing time).
    3. Search the dual graph (faces linked across gates) from the start's face to the goal's face with A* on the
       arrival time: the robot crosses a gate at the middle of its free part at the time it gets there at vMax; a
       gate that is closed then may be waited for (up to max_wait) until it opens. The result is the channel: the
       sequence of gate crossings (positions and times). If the goal's face is not reached within the space's
       time window, the channel to the face nearest the goal is used.
    4. Follow the channel: every control period, head for the next crossing point (slowed down to get there no
       earlier than its crossing time), then for the goal, choosing the velocity closest to that preference outside
       every obstacle's velocity obstacle over local_horizon (the same selection as VO). The roll-out against the
       predicted obstacles is the state-time path; every segment is checked with the exact motion validator and the
       first rejected one ends it (an approximate solution). Steps 1-3 make the policy, PolicyPlanner rolls it out.

    Parameters (declareParam):
    - `control_period` (s, (0, 1]): the period of the channel follower and of the path's waypoints (PolicyPlanner).
    - `gate_margin` (m, [0, 1]): clearance kept from each gate end beyond its safe distance, and the margin of the
      follower's velocity obstacles. Larger keeps away from people and closes more gates.
    - `max_wait` (s, [0, 10]): the longest wait before a closed gate that the search accepts. 0 never waits (only
      gates open on arrival); longer finds channels through busy crossings at the price of waiting.
    - `local_horizon` (s, [0.1, 10]): time horizon of the follower's velocity obstacles. Short lets the channel
      lead; long makes the follower a VO planner that ignores the channel more often.

    Simplifications, since the paper's full text was not available to the implementer: the triangulation is built
    once per planning call, at t0, and its topology is assumed to hold over the horizon (the robot re-plans every
    control period in the closed loop); gate ends move at their velocities at t0; the crossing point is the middle
    of the gate's free part, not an optimized pathway; the local motion is the velocity-obstacle selection of VO
    rather than the paper's own controller.

    @par External documentation
    C. Cao, P. Trautman and S. Iba, "Dynamic Channel: A Planning Framework for Crowd Navigation", ICRA 2019,
    arXiv:1903.00143. */
class DynamicChannelPlanner : public PolicyPlanner
{
public:
    /** \brief When a gate between two discs in constant-velocity motion is too narrow: |dp + dv tau| < minWidth
        exactly while tau is in the open interval (closedFrom, closedUntil). Always open: an empty interval
        (closedFrom = +inf, closedUntil = -inf); always closed: (-inf, +inf). Times are relative to the time at which
        dp and dv are taken, s. */
    struct GateSchedule
    {
        double closedFrom;
        double closedUntil;

        /** \brief The schedule from the roots of |dv|^2 tau^2 + 2 (dp . dv) tau + |dp|^2 - minWidth^2 = 0. dp in m,
            dv in m/s, minWidth in m (non-negative). A gate that only touches minWidth at one instant is open. */
        static GateSchedule compute(const Eigen::Vector2d &dp, const Eigen::Vector2d &dv, double minWidth);
        bool isOpen(double tau) const;
        /** \brief The earliest tau' >= tau at which the gate is open (+inf if it never is again). */
        double nextOpen(double tau) const;
    };

    /** \brief One gate crossing of the last channel. */
    struct ChannelWaypoint
    {
        /** Where the robot crosses the gate, m. */
        Eigen::Vector2d position;
        /** When, s (absolute, as the states' time). */
        double time;
        /** How long the search waited for the gate to open before this crossing, s. */
        double wait;
    };

    explicit DynamicChannelPlanner(const ompl::base::SpaceInformationPtr &si);
    ~DynamicChannelPlanner() override = default;

    /** \brief The roll-out (PolicyPlanner::getPlannerData) plus the properties "channel_gates INTEGER" and
        "channel_complete BOOLEAN" of the last channel. */
    void getPlannerData(ompl::base::PlannerData &data) const override;
    void clear() override;

    /** \brief Clearance from gate ends beyond their safe distance, m; in [0, 1]. */
    void setGateMargin(double margin);
    double getGateMargin() const { return gateMargin_; }

    /** \brief Longest accepted wait for a gate, s; in [0, 10]. */
    void setMaxWait(double wait);
    double getMaxWait() const { return maxWait_; }

    /** \brief Time horizon of the follower's velocity obstacles, s; in [0.1, 10]. */
    void setLocalHorizon(double horizon);
    double getLocalHorizon() const { return localHorizon_; }

    /** \brief The gate crossings of the last solve's channel, in order (empty when start and goal share a face). */
    const std::vector<ChannelWaypoint> &getLastChannel() const { return lastChannel_; }
    /** \brief Whether the last channel ends in the goal's face (otherwise in the face nearest the goal). */
    bool lastChannelReachesGoal() const { return lastChannelComplete_; }

protected:
    /** \brief Steps 1-3: searches the channel (kept for getLastChannel), then returns its follower, step 4. */
    Policy makePolicy(const PlanningQuery &query) override;

private:
    double gateMargin_{0.05};
    double maxWait_{2.0};
    double localHorizon_{1.0};
    std::vector<ChannelWaypoint> lastChannel_;
    bool lastChannelComplete_{false};
};
}  // namespace stplan::planners
