#include "reactive/PolicyRollout.h"

#include <algorithm>
#include <cmath>

#include "stplan/spaces/StateTimeSpace.h"

namespace stplan::planners::detail
{
using spaces::StateTimeSpace;

Eigen::Vector2d PolicyRollout::fastestToward(const Eigen::Vector2d &position, const Eigen::Vector2d &target,
                                             double vMax, double duration)
{
    const Eigen::Vector2d delta = target - position;
    const double longest = delta.cwiseAbs().maxCoeff();
    if (!(longest > 0.0))
        return Eigen::Vector2d::Zero();
    // vMax on the longer axis, or exactly onto the target if it is closer than one period at that speed.
    const double scale = std::min(vMax / longest, duration > 0.0 ? 1.0 / duration : vMax / longest);
    return delta * scale;
}

PolicyRollout::Result PolicyRollout::run(const ompl::base::SpaceInformationPtr &si, const ompl::base::State *start,
                                         const ext::StateTimeGoalRegion &goal, const Policy &policy,
                                         double controlPeriod, double endTime,
                                         const ompl::base::PlannerTerminationCondition &ptc)
{
    const double vMax = si->getStateSpace()->as<StateTimeSpace>()->getVMax();
    Result result;
    result.path = std::make_shared<ompl::geometric::PathGeometric>(si, start);
    auto *next = si->allocState()->as<StateTimeSpace::StateType>();
    while (true)
    {
        auto *last = result.path->getState(result.path->getStateCount() - 1)->as<StateTimeSpace::StateType>();
        double distance = 0.0;
        if (goal.isSatisfied(last, &distance))
        {
            result.exact = true;
            break;
        }
        const double t = last->time();
        // Stop a hair before the end so that rounding never leaves a sliver of a segment.
        if (ptc() || t >= endTime - 1e-9 * std::max(1.0, std::abs(endTime)))
            break;
        const double duration = std::min(controlPeriod, endTime - t);
        const Eigen::Vector2d p = last->position();
        Eigen::Vector2d v = policy(p, t, duration);
        if (!v.allFinite())
            v.setZero();
        v = v.cwiseMax(-vMax).cwiseMin(vMax);
        next->set(p + v * duration, v, t + duration);
        const Eigen::Vector2d arriving = last->velocity();
        last->setVelocity(v);
        if (!si->checkMotion(last, next))
        {
            last->setVelocity(arriving);
            result.truncated = true;
            break;
        }
        result.path->append(next);
    }
    si->freeState(next);
    const auto *end = result.path->getState(result.path->getStateCount() - 1)->as<StateTimeSpace::StateType>();
    result.distanceToGoal = (end->position() - goal.getGoalPosition()).norm();
    return result;
}

ompl::base::PlannerStatus PolicyRollout::report(const ompl::base::ProblemDefinitionPtr &pdef, const Result &result,
                                                const std::string &plannerName)
{
    // A copy: whoever takes the solution may simplify it in place, and the planner keeps its own for PlannerData.
    pdef->addSolutionPath(std::make_shared<ompl::geometric::PathGeometric>(*result.path), !result.exact,
                          result.exact ? 0.0 : result.distanceToGoal, plannerName);
    return result.exact ? ompl::base::PlannerStatus::EXACT_SOLUTION : ompl::base::PlannerStatus::APPROXIMATE_SOLUTION;
}

void PolicyRollout::addToPlannerData(const ompl::geometric::PathGeometric &path, bool exact,
                                     ompl::base::PlannerData &data)
{
    const std::size_t n = path.getStateCount();
    for (std::size_t i = 0; i < n; ++i)
    {
        const ompl::base::PlannerDataVertex vertex(path.getState(i));
        if (i == 0)
            data.addStartVertex(vertex);
        else if (i + 1 == n && exact)
            data.addGoalVertex(vertex);
        else
            data.addVertex(vertex);
        if (i > 0)
            data.addEdge(ompl::base::PlannerDataVertex(path.getState(i - 1)), vertex);
    }
}
}  // namespace stplan::planners::detail
