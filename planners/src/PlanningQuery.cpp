#include "stplan/planners/PlanningQuery.h"

#include <ompl/util/Console.h>

namespace stplan::planners
{
PlanningQuery PlanningQuery::read(const std::string &plannerName, const ompl::base::ProblemDefinitionPtr &pdef,
                                  const ompl::base::SpaceInformationPtr &si,
                                  ompl::base::PlannerInputStates &inputStates, const Needs &needs)
{
    PlanningQuery query;
    query.goal = dynamic_cast<const ext::StateTimeGoalRegion *>(pdef->getGoal().get());
    if (!query.goal)
    {
        OMPL_ERROR("%s: the goal must be a StateTimeGoalRegion", plannerName.c_str());
        query.status = ompl::base::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
        return query;
    }
    if (needs.withoutChecker != ompl::base::PlannerStatus::UNKNOWN)
    {
        query.checker = std::dynamic_pointer_cast<const ext::StateTimeValidityChecker>(si->getStateValidityChecker());
        if (!query.checker)
        {
            OMPL_ERROR("%s: the validity checker must be a StateTimeValidityChecker", plannerName.c_str());
            query.status = needs.withoutChecker;
            return query;
        }
    }
    if (needs.fromFirstStart)
        inputStates.restart();
    query.start = inputStates.nextStart();
    if (!query.start)
    {
        OMPL_ERROR("%s: no valid start state", plannerName.c_str());
        query.status = ompl::base::PlannerStatus::INVALID_START;
    }
    return query;
}
}  // namespace stplan::planners
