#pragma once

#include <ompl/base/OptimizationObjective.h>

namespace stplan::ext
{
OMPL_CLASS_FORWARD(ArrivalTimeObjective);

/** \brief The optimization objective of state-time planning: arrive as early as possible. The cost of a motion
    s1 -> s2 is its duration t2 - t1 (s), so the cost of a path is its arrival time minus its start time, whatever
    way it takes.

    Motions that the motion validator would reject for their timing (time not moving forward, or faster than vMax
    on an axis) cost +inf, so that optimizing planners never prefer them and the cost is non-negative. The cost is
    not symmetric (isSymmetric() is false): RRT* and friends then evaluate every motion in the direction it is
    driven.

    Heuristics (both admissible, and exact up to a factor 1 - 1e-6 in the absence of obstacles):
    - motionCostHeuristic(s1, s2) is motionCost(s1, s2) times 1 - 1e-6: every admissible path from s1 to s2 lasts
      exactly t2 - t1, and none exists when the straight motion is too fast.
    - costToGo(s, goal) is the shortest time to reach the goal region at vMax per axis, times 1 - 1e-6: for a
      StateTimeGoalRegion of centre g and threshold r, max(|g - p|_inf - r, (|g - p|_2 - r) / sqrt(2), 0) / vMax;
      0 (trivially admissible) for any other goal.
    The deflation keeps the heuristic strictly below the cost of every path. With the exact values, the vertices of
    BIT*'s best path have a lower bound equal to the solution cost, OMPL 1.5.2's BIT* prunes them as "no better",
    and then crashes walking the broken path (BITstar::bestPathFromGoalToStart).

    The default cost threshold is 0, which no path reaches: optimizing planners use their whole time budget.

    Requires a stplan::spaces::StateTimeSpace (throws stplan::world::Exception otherwise).

    @par External documentation
    OMPL's optimal planning tutorial, https://ompl.kavrakilab.org/optimalPlanningTutorial.html, and
    ompl::base::PathLengthOptimizationObjective, whose shape this follows. */
class ArrivalTimeObjective : public ompl::base::OptimizationObjective
{
public:
    explicit ArrivalTimeObjective(const ompl::base::SpaceInformationPtr &si);

    /** \brief Zero: only time is paid for. */
    ompl::base::Cost stateCost(const ompl::base::State *s) const override;
    /** \brief t2 - t1 (s) for an admissible motion, +inf otherwise. */
    ompl::base::Cost motionCost(const ompl::base::State *s1, const ompl::base::State *s2) const override;
    /** \brief motionCost() times 1 - 1e-6: a strict lower bound on the duration of any admissible path. */
    ompl::base::Cost motionCostHeuristic(const ompl::base::State *s1, const ompl::base::State *s2) const override;
    /** \brief False: the duration of s1 -> s2 is the negative of that of s2 -> s1. */
    bool isSymmetric() const override;

    /** \brief OMPL's rejection sampler of the informed set, with at most 100 attempts per sample whatever the planner
        asks for. The informed set of this objective is thin (the heuristics are nearly exact), and BIT* asks for an
        unbounded number of attempts: it would never return from its sampler once a direct path is found. */
    ompl::base::InformedSamplerPtr allocInformedStateSampler(const ompl::base::ProblemDefinitionPtr &probDefn,
                                                             unsigned int maxNumberCalls) const override;

    /** \brief The shortest time (s) from the state to the goal region at vMax per axis; see the class description. */
    ompl::base::Cost timeToGo(const ompl::base::State *state, const ompl::base::Goal *goal) const;

private:
    double vMax() const;
};
}  // namespace stplan::ext
