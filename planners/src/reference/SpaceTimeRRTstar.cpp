#include "stplan/planners/reference/SpaceTimeRRTstar.h"

#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <ompl/util/String.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "SearchTreeData.h"
#include "reference/StraightMotionCheck.h"
#include "stplan/ompl_ext/StateTimeGoalRegion.h"
#include "stplan/optimization/PathMetrics.h"
#include "stplan/planners/PlanningQuery.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace stplan::planners
{
using spaces::StateTimeSpace;

namespace
{
constexpr double INF = std::numeric_limits<double>::infinity();
/** The most extensions of one greedy connect, and how many between two looks at the termination condition. */
constexpr int MAX_CONNECT_STEPS = 10000;
constexpr int CONNECT_STEPS_PER_CHECK = 64;
/** The longest time bound, s after the start: growing it further only loses precision on the way to infinity. */
constexpr double MAX_TIME_BOUND = 1e7;

/** A tree vertex: a position at a time. In the start tree the parent is earlier; in the goal tree it is later, and
    `arrival` is the time of the goal state at the root. */
struct Vertex
{
    Eigen::Vector2d position;
    double time;
    int parent;
    double arrival;
    bool alive;
};

double chebyshev(const Eigen::Vector2d &a, const Eigen::Vector2d &b)
{
    return (a - b).cwiseAbs().maxCoeff();
}

/** Whether the straight motion from (p0, t0) to (p1, t1) goes forward in time within the per-axis speed limit. */
bool reachable(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1, double t1, double vMax)
{
    // The motion validator allows 1e-9 of vMax for rounding; this allows a tenth of that, so that a vertex placed
    // on a motion at full speed can still reach that motion's end.
    return t1 > t0 && chebyshev(p0, p1) <= vMax * (t1 - t0) * (1.0 + 1e-10);
}

/** One solve's trees and best solution. */
struct SearchTrees
{
    /** trees[0] grows forward from the start, trees[1] backward from the goal states. */
    std::vector<Vertex> trees[2];
    /** The best solution's (position, time) sequence, start first, and its arrival time (+inf without one). */
    std::vector<std::pair<Eigen::Vector2d, double>> best;
    double bestArrival{INF};
    double startTime{0.0};
    int solutions{0};
    /** Wall-clock time from the call's start to its first solution, s (+inf without one). */
    double firstSolutionSeconds{INF};
    /** The first solution's arrival time, s after the start (+inf without one). */
    double firstArrival{INF};
};
}  // namespace

/** One solve's trees and best solution, kept for getPlannerData, with the states getPlannerData shows them in. */
struct SpaceTimeRRTstar::Search : SearchTrees
{
    ompl::base::SpaceInformationPtr si;
    mutable std::vector<ompl::base::State *> states;

    ~Search()
    {
        for (auto *s : states)
            si->freeState(s);
    }
};

SpaceTimeRRTstar::SpaceTimeRRTstar(const ompl::base::SpaceInformationPtr &si) : ompl::base::Planner(si, "STRRTstar")
{
    if (!dynamic_cast<const StateTimeSpace *>(si->getStateSpace().get()))
        throw world::Exception("STRRTstar: the state space must be a stplan::spaces::StateTimeSpace");
    specs_.approximateSolutions = true;
    specs_.optimizingPaths = true;
    specs_.directed = true;
    declareParam<double>("range", this, &SpaceTimeRRTstar::setRange, &SpaceTimeRRTstar::getRange, "0.05:0.05:1000.0");
    declareParam<int>("batch_size", this, &SpaceTimeRRTstar::setBatchSize, &SpaceTimeRRTstar::getBatchSize,
                      "1:1:1000000");
    declareParam<double>("time_bound_factor", this, &SpaceTimeRRTstar::setTimeBoundFactor,
                         &SpaceTimeRRTstar::getTimeBoundFactor, "1.1:0.1:100.0");
    declareParam<double>("initial_time_bound_factor", this, &SpaceTimeRRTstar::setInitialTimeBoundFactor,
                         &SpaceTimeRRTstar::getInitialTimeBoundFactor, "1.0:0.1:100.0");
}

SpaceTimeRRTstar::~SpaceTimeRRTstar() = default;

void SpaceTimeRRTstar::setRange(double range)
{
    if (!(range >= 0.05 && range <= 1000.0))
        throw world::Exception("STRRTstar: range must be in [0.05, 1000] m");
    range_ = range;
}

void SpaceTimeRRTstar::setBatchSize(int size)
{
    if (size < 1 || size > 1000000)
        throw world::Exception("STRRTstar: batch_size must be in [1, 1000000]");
    batchSize_ = size;
}

void SpaceTimeRRTstar::setTimeBoundFactor(double factor)
{
    if (!(factor > 1.0 && factor <= 100.0))
        throw world::Exception("STRRTstar: time_bound_factor must be in (1, 100]");
    timeBoundFactor_ = factor;
}

void SpaceTimeRRTstar::setInitialTimeBoundFactor(double factor)
{
    if (!(factor >= 1.0 && factor <= 100.0))
        throw world::Exception("STRRTstar: initial_time_bound_factor must be in [1, 100]");
    initialTimeBoundFactor_ = factor;
}

double SpaceTimeRRTstar::getBestArrival() const
{
    return search_ ? search_->bestArrival - search_->startTime : INF;
}

double SpaceTimeRRTstar::getFirstSolutionSeconds() const
{
    return search_ ? search_->firstSolutionSeconds : INF;
}

double SpaceTimeRRTstar::getFirstArrival() const
{
    return search_ ? search_->firstArrival : INF;
}

int SpaceTimeRRTstar::getSolutionCount() const
{
    return search_ ? search_->solutions : 0;
}

std::size_t SpaceTimeRRTstar::getVertexCount() const
{
    if (!search_)
        return 0;
    std::size_t count = 0;
    for (const auto &tree : search_->trees)
        count +=
            static_cast<std::size_t>(std::count_if(tree.begin(), tree.end(), [](const Vertex &v) { return v.alive; }));
    return count;
}

void SpaceTimeRRTstar::clear()
{
    Planner::clear();
    search_.reset();
}

namespace
{
/** One solve's search, step by step: the query's geometry, the sampling bounds, and the loop's counters, over the
    Search's trees. The steps keep the original order of random draws and validity checks. */
struct RrtSolve
{
    ompl::RNG &rng;
    SearchTrees &search;
    const std::string &name;
    const double range;
    const long batchSize;
    const double timeBoundFactor;
    const double vMax;
    const Eigen::Vector2d goal;
    const Eigen::Vector2d origin;
    const double t0;
    const double shortest;
    const std::chrono::steady_clock::time_point began;
    std::vector<Vertex> &forward;
    std::vector<Vertex> &backward;
    Eigen::Vector2d lower;
    Eigen::Vector2d upper;
    detail::StraightMotionCheck check;
    /** The time bound, and whether the goal tree has a live vertex (set when a goal state is added, recounted after
        pruning). */
    double bound{0.0};
    bool goalTreeLive{false};
    long samples{0};
    long batchEnd{0};
    int grow{0};  // the tree that grows towards the sample: alternates

    RrtSolve(const ompl::base::SpaceInformationPtr &si_, ompl::RNG &rng_, SearchTrees &search_,
             const std::string &name_, double range_, long batchSize_, double timeBoundFactor_, double vMax_,
             const Eigen::Vector2d &goal_, const Eigen::Vector2d &origin_, double t0_, double shortest_,
             std::chrono::steady_clock::time_point began_)
        : rng(rng_),
          search(search_),
          name(name_),
          range(range_),
          batchSize(batchSize_),
          timeBoundFactor(timeBoundFactor_),
          vMax(vMax_),
          goal(goal_),
          origin(origin_),
          t0(t0_),
          shortest(shortest_),
          began(began_),
          forward(search_.trees[0]),
          backward(search_.trees[1]),
          check(si_)
    {
    }

    bool stateValid(const Eigen::Vector2d &p, double t) { return check.state(p, t); }
    /** The motion in time order, whichever tree it is added to. */
    bool motionValid(const Eigen::Vector2d &p0, double ta, const Eigen::Vector2d &p1, double tb)
    {
        return check.motion(p0, ta, p1, tb);
    }
    double distance(const Vertex &v, const Eigen::Vector2d &p, double t) const
    {
        return (v.position - p).norm() + vMax * std::abs(v.time - t);
    }
    /** Whether vertex v of tree k can be joined to (p, t) in that tree's direction of time. */
    bool joinable(int k, const Vertex &v, const Eigen::Vector2d &p, double t) const
    {
        return k == 0 ? reachable(v.position, v.time, p, t, vMax) : reachable(p, t, v.position, v.time, vMax);
    }

    /** The live vertex of tree k nearest (p, t) that can be joined to it, or -1. */
    int nearest(int k, const Eigen::Vector2d &p, double t) const
    {
        int best = -1;
        double bestDistance = INF;
        const auto &tree = search.trees[k];
        for (std::size_t i = 0; i < tree.size(); ++i)
            if (tree[i].alive && joinable(k, tree[i], p, t))
            {
                const double d = distance(tree[i], p, t);
                if (d < bestDistance)
                {
                    bestDistance = d;
                    best = static_cast<int>(i);
                }
            }
        return best;
    }

    /** Extends tree k from its nearest joinable vertex towards (p, t) by at most range; returns the new vertex or
        -1. `reached` says whether the new vertex is (p, t) itself. */
    int extend(int k, const Eigen::Vector2d &p, double t, bool *reached)
    {
        *reached = false;
        const int n = nearest(k, p, t);
        if (n < 0)
            return -1;
        const Vertex near = search.trees[k][static_cast<std::size_t>(n)];
        const double d = distance(near, p, t);
        Eigen::Vector2d q = p;
        double tq = t;
        if (d > range)
        {
            const double f = range / d;
            q = near.position + f * (p - near.position);
            tq = near.time + f * (t - near.time);
        }
        else
            *reached = true;
        const bool valid =
            k == 0 ? motionValid(near.position, near.time, q, tq) : motionValid(q, tq, near.position, near.time);
        if (!valid)
        {
            *reached = false;
            return -1;
        }
        search.trees[k].push_back({q, tq, n, near.arrival, true});
        return static_cast<int>(search.trees[k].size()) - 1;
    }

    /** Up to four draws of a goal time in [low, high); the first valid one before the best arrival starts a goal
        state in the goal tree. */
    void addGoalStates(double low, double high)
    {
        for (int attempt = 0; attempt < 4; ++attempt)
        {
            const double t = rng.uniformReal(low, high);
            if (t > t0 + shortest && stateValid(goal, t) && t < search.bestArrival)
            {
                backward.push_back({goal, t, -1, t, true});
                goalTreeLive = true;
                return;
            }
        }
    }

    /** A new solution through vertex a of the start tree and vertex b of the goal tree at the same state: kept if
        it arrives earlier than the best, then the bound drops to it and both trees are pruned. */
    void recordSolution(int a, int b)
    {
        const double arrival = backward[static_cast<std::size_t>(b)].arrival;
        if (!(arrival < search.bestArrival))
            return;
        std::vector<std::pair<Eigen::Vector2d, double>> chain;
        for (int i = a; i >= 0; i = forward[static_cast<std::size_t>(i)].parent)
            chain.emplace_back(forward[static_cast<std::size_t>(i)].position,
                               forward[static_cast<std::size_t>(i)].time);
        std::reverse(chain.begin(), chain.end());
        for (int i = backward[static_cast<std::size_t>(b)].parent; i >= 0;
             i = backward[static_cast<std::size_t>(i)].parent)
            chain.emplace_back(backward[static_cast<std::size_t>(i)].position,
                               backward[static_cast<std::size_t>(i)].time);
        search.best = std::move(chain);
        search.bestArrival = arrival;
        if (++search.solutions == 1)
        {
            search.firstSolutionSeconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
            search.firstArrival = arrival - t0;
        }
        bound = arrival;
        // Prune what cannot arrive earlier: a start-tree vertex's time plus its shortest travel time to the goal
        // (its subtree's bounds are no lower), a goal-tree vertex's arrival.
        for (std::size_t i = 1; i < forward.size(); ++i)
            if (forward[i].time + chebyshev(forward[i].position, goal) / vMax >= arrival)
                forward[i].alive = false;
        for (auto &v : backward)
            if (v.arrival >= arrival)
                v.alive = false;
        goalTreeLive = std::any_of(backward.begin(), backward.end(), [](const Vertex &v) { return v.alive; });
        OMPL_DEBUG("%s: solution %d arrives %.3f s after the start", name.c_str(), search.solutions, arrival - t0);
    }

    /** At a batch's end, and whenever the goal tree has no live vertex, more goal states. */
    void refreshGoalStates()
    {
        if (samples >= batchEnd)
        {
            // After a batch without a solution: a later bound, and goal states in the new stretch of time. After a
            // solution, the bound is the best arrival, and each batch brings a goal state before it.
            batchEnd += batchSize;
            if (search.solutions == 0)
            {
                const double previous = bound;
                bound = std::min(t0 + (bound - t0) * timeBoundFactor, std::max(previous, t0 + MAX_TIME_BOUND));
                addGoalStates(previous, bound);
            }
            else
                addGoalStates(t0 + shortest, bound);
        }
        if (!goalTreeLive)
            addGoalStates(t0 + shortest, bound);
    }

    /** Connects the other tree than k to tree k's new vertex `added`, greedily, for as long as each step gets closer
        (a small range over a long way takes many steps: they are capped, and the termination condition is looked
        at meanwhile); a connection is recorded as a solution. */
    void connect(int k, int added, const ompl::base::PlannerTerminationCondition &ptc)
    {
        const Vertex target = search.trees[k][static_cast<std::size_t>(added)];
        const int other = 1 - k;
        bool reached = false;
        int steps = 0;
        for (double left = INF;;)
        {
            if (++steps > MAX_CONNECT_STEPS || (steps % CONNECT_STEPS_PER_CHECK == 0 && ptc()))
                break;
            const int joined = extend(other, target.position, target.time, &reached);
            if (joined < 0)
                break;
            const double now =
                distance(search.trees[other][static_cast<std::size_t>(joined)], target.position, target.time);
            if (!reached && !(now < left - 1e-9))
                break;
            left = now;
            if (reached)
            {
                if (k == 0)
                    recordSolution(added, joined);
                else
                    recordSolution(joined, added);
                break;
            }
        }
    }

    /** One iteration: goal states as needed, a sample reachable from the start that can reach the goal within the
        bound, the alternating tree grown towards it, and the other tree connected to the new vertex. */
    void iterate(const ompl::base::PlannerTerminationCondition &ptc)
    {
        refreshGoalStates();
        ++samples;
        const Eigen::Vector2d p(rng.uniformReal(lower.x(), upper.x()), rng.uniformReal(lower.y(), upper.y()));
        const double earliest = t0 + chebyshev(origin, p) / vMax;
        const double latest = bound - chebyshev(p, goal) / vMax;
        if (!(latest > earliest))
            return;
        const double t = rng.uniformReal(earliest, latest);
        if (!stateValid(p, t))
            return;

        const int k = grow;
        grow = 1 - grow;
        bool reached = false;
        const int added = extend(k, p, t, &reached);
        if (added < 0)
            return;
        connect(k, added, ptc);
    }

    /** The result's (position, time) sequence: the best solution, or the path to the start-tree vertex nearest the
        goal (its distance to the goal in `difference`). */
    std::vector<std::pair<Eigen::Vector2d, double>> resultChain(double *difference) const
    {
        std::vector<std::pair<Eigen::Vector2d, double>> chain = search.best;
        if (!chain.empty())
            return chain;
        int closest = 0;
        double closestDistance = (origin - goal).norm();
        for (std::size_t i = 1; i < forward.size(); ++i)
        {
            const double d = (forward[i].position - goal).norm();
            if (d < closestDistance)
            {
                closestDistance = d;
                closest = static_cast<int>(i);
            }
        }
        for (int i = closest; i >= 0; i = forward[static_cast<std::size_t>(i)].parent)
            chain.emplace_back(forward[static_cast<std::size_t>(i)].position,
                               forward[static_cast<std::size_t>(i)].time);
        std::reverse(chain.begin(), chain.end());
        *difference = closestDistance;
        return chain;
    }
};

/** The path through a (position, time) sequence after the start, each state with its segment's chord velocity. */
ompl::geometric::PathGeometricPtr chainPath(const ompl::base::SpaceInformationPtr &si, const ompl::base::State *start,
                                            const std::vector<std::pair<Eigen::Vector2d, double>> &chain)
{
    auto path = std::make_shared<ompl::geometric::PathGeometric>(si, start);
    ompl::base::State *state = si->allocState();
    for (std::size_t i = 1; i < chain.size(); ++i)
    {
        const auto &[p0, ta] = chain[i - 1];
        const auto &[p1, tb] = chain[i];
        state->as<StateTimeSpace::StateType>()->set(p1, (p1 - p0) / (tb - ta), tb);
        path->append(state);
    }
    si->freeState(state);
    return path;
}
}  // namespace

ompl::base::PlannerStatus SpaceTimeRRTstar::solve(const ompl::base::PlannerTerminationCondition &ptc)
{
    const PlanningQuery query =
        PlanningQuery::read(*this, pis_, {ompl::base::PlannerStatus::UNKNOWN, /*fromFirstStart=*/true});
    if (query.status != ompl::base::PlannerStatus::UNKNOWN)
        return query.status;
    const auto *start = query.start->as<StateTimeSpace::StateType>();
    const double vMax = si_->getStateSpace()->as<StateTimeSpace>()->getVMax();
    const Eigen::Vector2d goal = query.goal->getGoalPosition();
    const Eigen::Vector2d origin = start->position();
    const double t0 = start->time();
    const double shortest = chebyshev(origin, goal) / vMax;

    const auto began = std::chrono::steady_clock::now();
    search_ = std::make_unique<Search>();
    Search &search = *search_;
    search.si = si_;
    search.startTime = t0;
    search.trees[0].push_back({origin, t0, -1, INF, true});

    RrtSolve run(si_, rng_, search, getName(), range_, batchSize_, timeBoundFactor_, vMax, goal, origin, t0, shortest,
                 began);
    // Bounds of the position samples: the workspace's box (the validity checker rejects what lies outside).
    const auto *space = si_->getStateSpace()->as<StateTimeSpace>();
    const auto &positionBounds = space->getPositionSpace()->getBounds();
    run.lower = Eigen::Vector2d(positionBounds.low[0], positionBounds.low[1]);
    run.upper = Eigen::Vector2d(positionBounds.high[0], positionBounds.high[1]);

    // The time bound, and the goal states that start the goal tree.
    run.bound = t0 + std::max(initialTimeBoundFactor_ * shortest, 1e-3);
    run.addGoalStates(t0 + shortest, run.bound);
    run.batchEnd = batchSize_;
    while (!ptc())
        run.iterate(ptc);

    double difference = 0.0;
    const std::vector<std::pair<Eigen::Vector2d, double>> chain = run.resultChain(&difference);
    const bool exact = !search.best.empty();
    auto path = chainPath(si_, query.start, chain);
    // Checked again as a whole path: the first segment leaves from the robot's own state.
    if (std::isfinite(optimization::firstInvalidTime(*path)))
    {
        OMPL_ERROR("%s: a segment of the assembled path failed the motion validator", getName().c_str());
        return ompl::base::PlannerStatus::CRASH;
    }
    if (exact)
    {
        pdef_->addSolutionPath(path, false, 0.0, getName());
        return ompl::base::PlannerStatus::EXACT_SOLUTION;
    }
    if (path->getStateCount() < 2)
        return ompl::base::PlannerStatus::TIMEOUT;
    pdef_->addSolutionPath(path, true, difference, getName());
    return ompl::base::PlannerStatus::APPROXIMATE_SOLUTION;
}

void SpaceTimeRRTstar::getPlannerData(ompl::base::PlannerData &data) const
{
    Planner::getPlannerData(data);
    if (!search_)
        return;
    // OMPL's Benchmark records these as run properties.
    data.properties["first_solution_time_s REAL"] = ompl::toString(search_->firstSolutionSeconds);
    data.properties["solutions INTEGER"] = std::to_string(search_->solutions);
    // Both trees, the start tree's vertices first; goal-tree edges run forward in time, from a vertex to its parent.
    auto &states = search_->states;
    const auto &forward = search_->trees[0];
    const auto &backward = search_->trees[1];
    const std::size_t total = forward.size() + backward.size();
    while (states.size() < total)
        states.push_back(si_->allocState());
    for (std::size_t i = 0; i < total; ++i)
    {
        const Vertex &v = i < forward.size() ? forward[i] : backward[i - forward.size()];
        states[i]->as<StateTimeSpace::StateType>()->set(v.position, Eigen::Vector2d::Zero(), v.time);
    }
    std::vector<ompl::base::State *> startTree(states.begin(), states.begin() + static_cast<long>(forward.size()));
    detail::addSearchTree(data, startTree, -1, [&](std::size_t i) { return forward[i].parent; });
    for (std::size_t i = 0; i < backward.size(); ++i)
    {
        const ompl::base::PlannerDataVertex vertex(states[forward.size() + i]);
        if (backward[i].parent < 0)
            data.addGoalVertex(vertex);
        else
        {
            data.addVertex(vertex);
            data.addEdge(vertex, ompl::base::PlannerDataVertex(
                                     states[forward.size() + static_cast<std::size_t>(backward[i].parent)]));
        }
    }
}
}  // namespace stplan::planners
