#pragma once

#include <ompl/base/Planner.h>

#include "stplan/ompl_ext/SelfValidatingPlanner.h"

namespace stplan::planners
{
OMPL_CLASS_FORWARD(StraightLinePlanner);

/** \brief The simplest honest state-time planner, registered as `Straight`: one straight motion from the start to
    the goal position at the fastest admissible speed (vMax on the longer axis), checked by the exact motion
    validator. If the motion is valid, that is an exact solution; if it is not, the planner fails (ABORT) rather
    than return a motion it knows to collide. It never waits and never steers: it is the lower bound every real
    planner must beat. (Returning the valid prefix instead would park the robot at the predicted point of contact,
    in the obstacle's way.)

    Requires a StateTimeSpace and a goal that is a StateTimeGoalRegion. */
class StraightLinePlanner : public ompl::base::Planner, public ext::SelfValidatingPlanner
{
public:
    explicit StraightLinePlanner(const ompl::base::SpaceInformationPtr &si);
    ~StraightLinePlanner() override;

    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
    void getPlannerData(ompl::base::PlannerData &data) const override;
    void clear() override;

    /** \brief Fraction of vMax to drive at, in (0, 1]. */
    void setSpeedFraction(double fraction);
    double getSpeedFraction() const { return speedFraction_; }

private:
    double speedFraction_{1.0};
    /** The last solve's start and end, for getPlannerData. */
    ompl::base::State *lastStart_{nullptr};
    ompl::base::State *lastEnd_{nullptr};
    /** Whether the last motion was valid. */
    bool lastExact_{false};

    void freeStates();
};
}  // namespace stplan::planners
