#include "stplan/planners/PlanningQuery.h"

#include <ompl/util/Console.h>

#include "stplan/world/Exception.h"

namespace stplan::planners
{
PlanningQuery PlanningQuery::read(ompl::base::Planner &planner, ompl::base::PlannerInputStates &inputStates,
                                  const Needs &needs)
{
    planner.checkValidity();
    const char *plannerName = planner.getName().c_str();
    PlanningQuery query;
    query.goal = dynamic_cast<const ext::StateTimeGoalRegion *>(planner.getProblemDefinition()->getGoal().get());
    if (!query.goal)
    {
        OMPL_ERROR("%s: the goal must be a StateTimeGoalRegion", plannerName);
        query.status = ompl::base::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
        return query;
    }
    if (needs.withoutChecker != ompl::base::PlannerStatus::UNKNOWN)
    {
        query.checker = std::dynamic_pointer_cast<const ext::StateTimeValidityChecker>(
            planner.getSpaceInformation()->getStateValidityChecker());
        if (!query.checker)
        {
            OMPL_ERROR("%s: the validity checker must be a StateTimeValidityChecker", plannerName);
            query.status = needs.withoutChecker;
            return query;
        }
    }
    if (needs.fromFirstStart)
        inputStates.restart();
    query.start = inputStates.nextStart();
    if (!query.start)
    {
        OMPL_ERROR("%s: no valid start state", plannerName);
        query.status = ompl::base::PlannerStatus::INVALID_START;
    }
    return query;
}

const ext::StateTimeValidityChecker &PlanningQuery::requireChecker(const ompl::base::Planner &planner)
{
    const auto *checker = dynamic_cast<const ext::StateTimeValidityChecker *>(
        planner.getSpaceInformation()->getStateValidityChecker().get());
    if (checker == nullptr)
        throw world::Exception(planner.getName() +
                               ": the validity checker must be a stplan::ext::StateTimeValidityChecker");
    return *checker;
}
}  // namespace stplan::planners
