#pragma once

#include <ompl/base/Planner.h>

namespace stplan::ext
{
/** \brief A mark for an ompl::base::Planner whose every reported solution path has already passed, segment by
    segment, the space information's motion validator (stplan's exact StateTimeMotionValidator on a
    StateTimeSetup), and runs forward in time.

    stplan's own planners carry it (ST-FE, Straight, WG, VO, DC, the `+TESDF` decorator over a marked planner) and
    so does ValidatedPlanner. StateTimeSetup wraps a planner without it in a ValidatedPlanner before planning, and
    OptimizingPlanner wraps an inner planner without it, because OMPL's own planners can report paths that go back
    in time on a state-time space (docs/DESIGN.md 6.6). Derive from it (besides ompl::base::Planner) only if the
    planner checks what it reports: AllPlannersTest checks every registered planner's paths independently. */
class SelfValidatingPlanner
{
public:
    virtual ~SelfValidatingPlanner() = default;

protected:
    SelfValidatingPlanner() = default;
    SelfValidatingPlanner(const SelfValidatingPlanner &) = default;
    SelfValidatingPlanner &operator=(const SelfValidatingPlanner &) = default;
};

/** \brief Whether planner carries the SelfValidatingPlanner mark (false for a null planner). */
inline bool isSelfValidating(const ompl::base::PlannerPtr &planner)
{
    return dynamic_cast<const SelfValidatingPlanner *>(planner.get()) != nullptr;
}
}  // namespace stplan::ext
