#pragma once

#include <ompl/base/PlannerData.h>

#include <cstddef>
#include <vector>

namespace stplan::planners::detail
{
/** \brief Adds a search tree to data, as OMPL's planners report theirs: states[0] is the start vertex, states[goal]
    (if goal >= 0) the goal vertex, every other state a vertex, and an edge from each state's parent (parentOf(i),
    negative for none) to it. */
template <class ParentOf>
void addSearchTree(ompl::base::PlannerData &data, const std::vector<ompl::base::State *> &states, int goal,
                   ParentOf &&parentOf)
{
    for (std::size_t i = 0; i < states.size(); ++i)
    {
        const ompl::base::PlannerDataVertex vertex(states[i]);
        if (i == 0)
            data.addStartVertex(vertex);
        else if (static_cast<int>(i) == goal)
            data.addGoalVertex(vertex);
        else
            data.addVertex(vertex);
        const int parent = parentOf(i);
        if (parent >= 0)
            data.addEdge(ompl::base::PlannerDataVertex(states[static_cast<std::size_t>(parent)]), vertex);
    }
}
}  // namespace stplan::planners::detail
