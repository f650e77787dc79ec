#pragma once

#include <ompl/base/Planner.h>

#include <map>
#include <string>

#include "stplan/planners/PlannerRegistry.h"

namespace stplan::benchmarks::detail
{
/** \brief What createConfiguredPlanner does with a parameter that the planner does not declare. */
enum class UndeclaredParameter
{
    /** Throw: every parameter is meant for this planner (eval, sweep). */
    REJECT,
    /** Leave it to the other planners of the run (bench, which checks that one of them declares it). */
    SKIP
};

/** \brief The named planner from the registry, with the parameters set by name through its declareParam table.
    Throws stplan::world::InputError ("--set planner.NAME=VALUE: ...") for an unknown planner, a value the planner
   rejects, and, with UndeclaredParameter::REJECT, a parameter it does not declare. */
ompl::base::PlannerPtr createConfiguredPlanner(const planners::PlannerRegistry &registry,
                                               const std::string &plannerName,
                                               const ompl::base::SpaceInformationPtr &si,
                                               const std::map<std::string, std::string> &parameters,
                                               UndeclaredParameter undeclared);
}  // namespace stplan::benchmarks::detail
