#pragma once

#include "stplan/planners/reactive/PolicyPlanner.h"

namespace stplan::planners
{
OMPL_CLASS_FORWARD(VelocityObstaclePlanner);

/** \brief Velocity obstacles, registered as `VO`: every control period the holonomic robot takes the admissible
    velocity closest to its preferred one (straight for the goal at the fastest admissible speed) that lies outside
    every obstacle's time-horizon velocity obstacle.

    The velocity obstacle of obstacle i (centre o_i, velocity w_i, safe distance r_i plus the safety margin) over
    the time horizon tau is VO_i = { v : |(p - o_i) + (v - w_i) s| < r_i for some s in [0, tau] }, a cone with apex
    w_i truncated by a disc; membership is tested exactly. Admissible means |vx|, |vy| <= vMax and the next control
    period stays inside the workspace. The closest admissible velocity is found among the exact candidates (the
    preferred velocity, its projections onto every cone leg and cut-off circle, the legs' crossings with each other
    and with the speed box) plus a polar grid. When none is admissible the robot takes the velocity with the least
    penalty 1 / (time to collision) + |v - v_pref| / vMax.

    Like WG, the planner produces its state-time path by rolling the policy forward against the predicted
    obstacles (the validity checker's environment, velocities read from the predicted tracks at each step) over
    the space's time window, at the control period; every segment is checked with the exact motion validator and
    the first rejected one ends the path (an approximate solution); PolicyPlanner does this part.

    Parameters (declareParam):
    - `control_period` (s, (0, 1]): the period of the policy and of the path's waypoints (PolicyPlanner).
    - `time_horizon` (s, [0.1, 10]): tau. Longer avoids earlier and more smoothly but, in a dense crowd, leaves no
      admissible velocity more often; shorter is greedier and reacts late.
    - `safety_margin` (m, [0, 1]): added to each safe distance in the velocity obstacles (not in the validity
      check). It absorbs the prediction's error at the price of narrower passages.

    Simplifications: a point robot with centre-to-centre safe distances; no reciprocity (obstacles are not assumed
    to avoid the robot, as in the original VO, unlike RVO/ORCA); the robot's dynamics are the space's (velocity
    changes instantly), so the generalized VO of Wilkie et al. reduces to the VO.

    @par External documentation
    P. Fiorini and Z. Shiller, "Motion Planning in Dynamic Environments Using Velocity Obstacles", IJRR 17(7), 1998,
    doi:10.1177/027836499801700706.
    D. Wilkie, J. van den Berg and D. Manocha, "Generalized Velocity Obstacles", IROS 2009,
    doi:10.1109/IROS.2009.5354175.
    The penalty of the fallback follows J. van den Berg, M. Lin and D. Manocha, "Reciprocal Velocity Obstacles for
    Real-Time Multi-Agent Navigation", ICRA 2008 (RVO2, https://github.com/snape/RVO2, is the reference library of
    this family). */
class VelocityObstaclePlanner : public PolicyPlanner
{
public:
    explicit VelocityObstaclePlanner(const ompl::base::SpaceInformationPtr &si);
    ~VelocityObstaclePlanner() override = default;

    /** \brief Time horizon tau of the velocity obstacles, s; in [0.1, 10]. */
    void setTimeHorizon(double horizon);
    double getTimeHorizon() const { return timeHorizon_; }

    /** \brief Margin added to every safe distance in the velocity obstacles, m; in [0, 1]. */
    void setSafetyMargin(double margin);
    double getSafetyMargin() const { return safetyMargin_; }

protected:
    /** \brief The admissible velocity closest to the fastest one toward the query's goal, outside every velocity
        obstacle over time_horizon. */
    Policy makePolicy(const PlanningQuery &query) override;

private:
    double timeHorizon_{2.0};
    double safetyMargin_{0.05};
};
}  // namespace stplan::planners
