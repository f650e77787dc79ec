#pragma once

#include <ompl/base/StateValidityChecker.h>

#include "stplan/world/DynamicEnvironment.h"

namespace stplan::ext
{
OMPL_CLASS_FORWARD(StateTimeValidityChecker);

/** \brief Validity of a state-time state (stplan::spaces::StateTimeSpace): finite, velocity within +-vMax per axis,
    position inside the workspace boundary, clear of every obstacle present at the state's time
    (|p - o_i(t)| >= C_i) and of every static polygon (StaticObstacles). The clearance is the smallest of the
    distance to the boundary, the distance to the nearest obstacle disc and the static clearance, in m, and is
    exact. */
class StateTimeValidityChecker : public ompl::base::StateValidityChecker
{
public:
    StateTimeValidityChecker(const ompl::base::SpaceInformationPtr &si, world::DynamicEnvironmentPtr environment);

    bool isValid(const ompl::base::State *state) const override;
    bool isValid(const ompl::base::State *state, double &dist) const override;
    double clearance(const ompl::base::State *state) const override;

    /** \brief The part of validity that does not depend on obstacles: finite, velocity within +-vMax per axis,
        inside the boundary. The motion validator uses it for a motion's end states, whose obstacle clearance the
        exact segment test already covers. */
    bool isAdmissible(const ompl::base::State *state) const;

    const world::DynamicEnvironmentPtr &getEnvironment() const { return environment_; }

private:
    world::DynamicEnvironmentPtr environment_;
};
}  // namespace stplan::ext
