#include "stplan/ompl_ext/ValidatedPlanner.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "stplan/ompl_ext/ArrivalTimeObjective.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace stplan::ext
{
using spaces::StateTimeSpace;

namespace
{
/** At most this many motions are checked when the best explored branch is looked for. */
constexpr int MAX_BRANCH_CHECKS = 20000;

std::string innerName(const ompl::base::PlannerPtr &inner)
{
    if (!inner)
        throw world::Exception("ValidatedPlanner: no inner planner");
    return inner->getName();
}
}  // namespace

ValidatedPlanner::ValidatedPlanner(const ompl::base::SpaceInformationPtr &si, ompl::base::PlannerPtr inner)
    : ValidatedPlanner(si, inner, innerName(inner))
{
}

ValidatedPlanner::ValidatedPlanner(const ompl::base::SpaceInformationPtr &si, ompl::base::PlannerPtr inner,
                                   const std::string &name)
    : ompl::base::Planner(si, name), inner_(std::move(inner))
{
    if (!inner_)
        throw world::Exception("ValidatedPlanner: no inner planner");
    if (inner_->getSpaceInformation() != si)
        throw world::Exception("ValidatedPlanner: " + getName() + " must use the same SpaceInformation");
    if (!dynamic_cast<const StateTimeSpace *>(si->getStateSpace().get()))
        throw world::Exception("ValidatedPlanner: the state space must be a stplan::spaces::StateTimeSpace");
    specs_ = inner_->getSpecs();
    specs_.approximateSolutions = true;
    params_.include(inner_->params());
    plannerProgressProperties_ = inner_->getPlannerProgressProperties();
}

void ValidatedPlanner::hideProgressProperties(const std::vector<std::string> &names)
{
    for (const auto &name : names)
        if (plannerProgressProperties_.erase(name) == 0)
            throw world::Exception("ValidatedPlanner: " + getName() + " has no progress property '" + name + "'");
}

bool ValidatedPlanner::startsAtAStart(const ompl::base::State *state) const
{
    for (unsigned int i = 0; i < pdef_->getStartStateCount(); ++i)
    {
        const auto *start = pdef_->getStartState(i)->as<StateTimeSpace::StateType>();
        const auto *s = state->as<StateTimeSpace::StateType>();
        if ((start->position() - s->position()).norm() <= 1e-9 && std::abs(start->time() - s->time()) <= 1e-9)
            return true;
    }
    return false;
}

void ValidatedPlanner::ensureObjective()
{
    if (pdef_ && !pdef_->hasOptimizationObjective())
        pdef_->setOptimizationObjective(std::make_shared<ArrivalTimeObjective>(si_));
}

void ValidatedPlanner::setProblemDefinition(const ompl::base::ProblemDefinitionPtr &pdef)
{
    Planner::setProblemDefinition(pdef);
    ensureObjective();
    inner_->setProblemDefinition(pdef);
}

void ValidatedPlanner::setup()
{
    Planner::setup();
    ensureObjective();
    if (inner_->getProblemDefinition() != pdef_)
        inner_->setProblemDefinition(pdef_);
    if (!inner_->isSetup())
        inner_->setup();
}

void ValidatedPlanner::checkValidity()
{
    Planner::checkValidity();
    inner_->checkValidity();
}

void ValidatedPlanner::clear()
{
    Planner::clear();
    inner_->clear();
    truncatedSegments_ = 0;
}

ompl::base::PlannerStatus ValidatedPlanner::solve(const ompl::base::PlannerTerminationCondition &ptc)
{
    checkValidity();
    truncatedSegments_ = 0;
    ompl::base::PlannerStatus status = ompl::base::PlannerStatus::CRASH;
    try
    {
        status = inner_->solve(ptc);
    }
    catch (const ompl::Exception &e)
    {
        // OMPL 1.5.2's LazyPRM throws "Could not find solution path" when start and goal share a roadmap component
        // that only infinite-cost (backward-in-time) edges connect. A planning outcome, not an error.
        OMPL_DEBUG("%s: %s", getName().c_str(), e.what());
    }
    catch (const world::Exception &e)
    {
        // stplan's errors were ompl::Exceptions before the world model left OMPL: still a failed query here.
        OMPL_DEBUG("%s: %s", getName().c_str(), e.what());
    }
    const std::vector<ompl::base::PlannerSolution> solutions = pdef_->getSolutions();
    pdef_->clearSolutionPaths();
    bool anyExact = false;
    bool any = false;
    for (const auto &solution : solutions)
    {
        const auto *path = dynamic_cast<const ompl::geometric::PathGeometric *>(solution.path_.get());
        if (!path || path->getStateCount() == 0)
            continue;
        if (!startsAtAStart(path->getState(0)))
        {
            // OMPL 1.5.2's RRTConnect can report a goal-tree branch as its approximate solution.
            truncatedSegments_ += path->getStateCount() - 1;
            continue;
        }
        std::vector<const ompl::base::State *> states{path->getState(0)};
        const std::size_t n = path->getStateCount();
        while (states.size() < n && si_->checkMotion(states.back(), path->getState(states.size())))
            states.push_back(path->getState(states.size()));
        truncatedSegments_ += n - states.size();
        if (states.size() < 2 && n > 1)
            continue;  // nothing of it survives but the start
        const bool exact = addSolution(states, !solution.approximate_ && states.size() == n,
                                       solution.plannerName_.empty() ? getName() : solution.plannerName_);
        anyExact = anyExact || exact;
        any = true;
    }
    if (truncatedSegments_ > 0)
        OMPL_DEBUG("%s: cut %zu solution segments the exact motion validator rejects", getName().c_str(),
                   truncatedSegments_);
    if (!any)
    {
        // Nothing valid from the planner itself: its best valid branch, as OMPL's tree planners report.
        const auto branch = bestExploredBranch();
        if (branch.size() >= 2)
        {
            anyExact = addSolution(branch, false, getName());
            any = true;
        }
    }
    if (anyExact)
        return ompl::base::PlannerStatus::EXACT_SOLUTION;
    if (any)
        return ompl::base::PlannerStatus::APPROXIMATE_SOLUTION;
    if (status == ompl::base::PlannerStatus::EXACT_SOLUTION ||
        status == ompl::base::PlannerStatus::APPROXIMATE_SOLUTION)
        return ompl::base::PlannerStatus::TIMEOUT;  // what it found did not survive the check
    return status;
}

bool ValidatedPlanner::addSolution(const std::vector<const ompl::base::State *> &states, bool exactCandidate,
                                   const std::string &plannerName)
{
    const double vMax = si_->getStateSpace()->as<StateTimeSpace>()->getVMax();
    auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
    for (const auto *state : states)
        path->append(state);
    // The space's convention: a state carries the velocity of the motion leaving it (the last, arriving).
    const std::size_t n = path->getStateCount();
    for (std::size_t i = 0; i + 1 < n; ++i)
    {
        auto *a = path->getState(i)->as<StateTimeSpace::StateType>();
        const auto *b = path->getState(i + 1)->as<StateTimeSpace::StateType>();
        const Eigen::Vector2d v = (b->position() - a->position()) / (b->time() - a->time());
        a->setVelocity(v.cwiseMax(-vMax).cwiseMin(vMax));
    }
    if (n >= 2)
        path->getState(n - 1)->as<StateTimeSpace::StateType>()->setVelocity(
            path->getState(n - 2)->as<StateTimeSpace::StateType>()->velocity());
    double distance = 0.0;
    const bool satisfied = pdef_->getGoal()->isSatisfied(path->getState(n - 1), &distance);
    const bool exact = exactCandidate && satisfied;
    pdef_->addSolutionPath(path, !exact, exact ? 0.0 : distance, plannerName);
    return exact;
}

std::vector<const ompl::base::State *> ValidatedPlanner::bestExploredBranch() const
{
    ompl::base::PlannerData data(si_);
    inner_->getPlannerData(data);
    const unsigned int n = data.numVertices();
    constexpr int UNSEEN = -2;
    std::vector<int> parent(n, UNSEEN);
    std::vector<unsigned int> queue;
    for (unsigned int i = 0; i < data.numStartVertices(); ++i)
    {
        const unsigned int index = data.getStartIndex(i);
        if (index < n && parent[index] == UNSEEN && startsAtAStart(data.getVertex(index).getState()))
        {
            parent[index] = -1;
            queue.push_back(index);
        }
    }
    if (queue.empty())
        return {};
    const auto &goal = pdef_->getGoal();
    const auto distanceOf = [&goal](const ompl::base::State *state)
    {
        double distance = std::numeric_limits<double>::infinity();
        goal->isSatisfied(state, &distance);
        return distance;
    };
    unsigned int best = queue.front();
    double bestDistance = distanceOf(data.getVertex(best).getState());
    // Breadth first along the edges the exact validator accepts (forward in time), with a bounded number of checks.
    int checks = MAX_BRANCH_CHECKS;
    std::vector<unsigned int> edges;
    for (std::size_t head = 0; head < queue.size() && checks > 0; ++head)
    {
        const unsigned int u = queue[head];
        const auto *from = data.getVertex(u).getState();
        edges.clear();
        data.getEdges(u, edges);
        for (const unsigned int v : edges)
        {
            if (v >= n || parent[v] != UNSEEN)
                continue;
            const auto *to = data.getVertex(v).getState();
            if (to->as<StateTimeSpace::StateType>()->time() <= from->as<StateTimeSpace::StateType>()->time())
                continue;
            if (--checks < 0)
                break;
            if (!si_->checkMotion(from, to))
                continue;
            parent[v] = static_cast<int>(u);
            queue.push_back(v);
            const double distance = distanceOf(to);
            if (distance < bestDistance)
            {
                bestDistance = distance;
                best = v;
            }
        }
    }
    std::vector<const ompl::base::State *> branch;
    for (int v = static_cast<int>(best); v >= 0; v = parent[static_cast<std::size_t>(v)])
        branch.push_back(data.getVertex(static_cast<unsigned int>(v)).getState());
    std::reverse(branch.begin(), branch.end());
    return branch;
}

void ValidatedPlanner::getPlannerData(ompl::base::PlannerData &data) const
{
    inner_->getPlannerData(data);
    data.properties["truncated_segments INTEGER"] = std::to_string(truncatedSegments_);
}
}  // namespace stplan::ext
