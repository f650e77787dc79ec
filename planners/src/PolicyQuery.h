#pragma once

#include <ompl/base/Planner.h>
#include <ompl/util/Console.h>

#include <memory>
#include <string>

#include "stplan/ompl_ext/StateTimeGoalRegion.h"
#include "stplan/ompl_ext/StateTimeValidityChecker.h"

namespace stplan::planners::detail
{
/** \brief What a reactive baseline (WG, VO, DC) reads from its problem before rolling its policy out: the
    state-time goal, the validity checker that holds the predicted obstacles, and the first valid start. When one is
    missing, status says what to return (and an OMPL error has been logged); otherwise it is UNKNOWN. */
struct PolicyQuery
{
    const ext::StateTimeGoalRegion *goal{nullptr};
    std::shared_ptr<ext::StateTimeValidityChecker> checker;
    const ompl::base::State *start{nullptr};
    ompl::base::PlannerStatus status{ompl::base::PlannerStatus::UNKNOWN};
};

inline PolicyQuery readPolicyQuery(const std::string &name, const ompl::base::ProblemDefinitionPtr &pdef,
                                   const ompl::base::SpaceInformationPtr &si, ompl::base::PlannerInputStates &pis)
{
    PolicyQuery query;
    query.goal = dynamic_cast<const ext::StateTimeGoalRegion *>(pdef->getGoal().get());
    if (!query.goal)
    {
        OMPL_ERROR("%s: the goal must be a StateTimeGoalRegion", name.c_str());
        query.status = ompl::base::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
        return query;
    }
    query.checker = std::dynamic_pointer_cast<ext::StateTimeValidityChecker>(si->getStateValidityChecker());
    if (!query.checker)
    {
        OMPL_ERROR("%s: the validity checker must be a StateTimeValidityChecker", name.c_str());
        query.status = ompl::base::PlannerStatus::CRASH;
        return query;
    }
    query.start = pis.nextStart();
    if (!query.start)
    {
        OMPL_ERROR("%s: no valid start state", name.c_str());
        query.status = ompl::base::PlannerStatus::INVALID_START;
    }
    return query;
}
}  // namespace stplan::planners::detail
