#include "stplan/planners/StateTimeAStar.h"

#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <unordered_map>

#include "TimedTriangleGraph.h"
#include "stplan/ompl_ext/StateTimeValidityChecker.h"
#include "stplan/planners/PlanningQuery.h"
#include "stplan/spaces/Exception.h"
#include "stplan/spaces/StateTimeSpace.h"

namespace stplan::planners
{
using spaces::StateTimeSpace;

namespace
{
constexpr double INF = std::numeric_limits<double>::infinity();

/** One motion primitive of PlaceNode: a velocity held for a duration. */
struct Primitive
{
    Eigen::Vector2d velocity;
    double duration;
    /** Unit heading (zero for a wait). */
    Eigen::Vector2d heading;
    /** Whether it makes progress along the start-goal line. */
    bool progresses;
};
}  // namespace

/** The state of one planning call: the graph, the nodes, OPEN. */
struct StateTimeAStar::Search
{
    struct Node
    {
        Eigen::Vector2d position;
        /** The velocity with which the node is reached (the robot's current velocity for the start). */
        Eigen::Vector2d velocity;
        double time;
        int slice;
        int face;
        double g;
        double f;
        int parent;
        bool closed;
    };
    std::vector<Node> nodes;
    /** States for getPlannerData, allocated on demand. */
    mutable std::vector<ompl::base::State *> states;
    int goalNode{-1};
    Eigen::Vector2d goal{0.0, 0.0};
    double goalArrival{0.0};
    ompl::base::SpaceInformationPtr si;

    ~Search()
    {
        for (auto *s : states)
            si->freeState(s);
    }
};

StateTimeAStar::StateTimeAStar(const ompl::base::SpaceInformationPtr &si) : ompl::base::Planner(si, "ST-FE")
{
    if (!dynamic_cast<const StateTimeSpace *>(si->getStateSpace().get()))
        throw Exception("ST-FE: the state space must be a stplan::spaces::StateTimeSpace");
    specs_.approximateSolutions = true;
    specs_.directed = true;
    specs_.optimizingPaths = false;
    declareParam<double>("time_step", this, &StateTimeAStar::setTimeStep, &StateTimeAStar::getTimeStep,
                         "0.01:0.01:1.0");
    declareParam<double>("horizon", this, &StateTimeAStar::setHorizon, &StateTimeAStar::getHorizon, "0.5:0.5:30.0");
    declareParam<int>("headings", this, &StateTimeAStar::setHeadings, &StateTimeAStar::getHeadings, "4:4:360");
    declareParam<int>("durations", this, &StateTimeAStar::setDurations, &StateTimeAStar::getDurations, "1:1:100");
    declareParam<double>("max_duration", this, &StateTimeAStar::setMaxDuration, &StateTimeAStar::getMaxDuration,
                         "0.1:0.1:5.0");
    declareParam<std::string>("cost_mode", this, &StateTimeAStar::setCostMode, &StateTimeAStar::getCostMode,
                              "navi_gate,navi_distance,time");
    declareParam<bool>("allow_wait", this, &StateTimeAStar::setAllowWait, &StateTimeAStar::getAllowWait, "0,1");
}

StateTimeAStar::~StateTimeAStar() = default;

void StateTimeAStar::setTimeStep(double timeStep)
{
    if (!(timeStep >= 0.01 && timeStep <= 1.0))
        throw Exception("ST-FE: time_step must be in [0.01, 1] s");
    timeStep_ = timeStep;
}

void StateTimeAStar::setHorizon(double horizon)
{
    if (!(horizon > 0.0 && std::isfinite(horizon)))
        throw Exception("ST-FE: horizon must be positive");
    horizon_ = horizon;
}

void StateTimeAStar::setHeadings(int headings)
{
    if (headings < 4 || headings > 360)
        throw Exception("ST-FE: headings must be in [4, 360]");
    headings_ = headings;
}

void StateTimeAStar::setDurations(int durations)
{
    if (durations < 1 || durations > 100)
        throw Exception("ST-FE: durations must be in [1, 100]");
    durations_ = durations;
}

void StateTimeAStar::setMaxDuration(double maxDuration)
{
    if (!(maxDuration > 0.0 && std::isfinite(maxDuration)))
        throw Exception("ST-FE: max_duration must be positive");
    maxDuration_ = maxDuration;
}

void StateTimeAStar::setCostMode(const std::string &mode)
{
    if (mode == "navi_gate")
        costMode_ = CostMode::NAVI_GATE;
    else if (mode == "navi_distance")
        costMode_ = CostMode::NAVI_DISTANCE;
    else if (mode == "time")
        costMode_ = CostMode::TIME;
    else
        throw Exception("ST-FE: cost_mode must be navi_gate, navi_distance or time, not " + mode);
}

std::string StateTimeAStar::getCostMode() const
{
    switch (costMode_)
    {
        case CostMode::NAVI_GATE:
            return "navi_gate";
        case CostMode::NAVI_DISTANCE:
            return "navi_distance";
        case CostMode::TIME:
            return "time";
    }
    return "navi_gate";
}

void StateTimeAStar::setAllowWait(bool allow)
{
    allowWait_ = allow;
}

std::size_t StateTimeAStar::getNodeCount() const
{
    return search_ ? search_->nodes.size() : 0;
}

void StateTimeAStar::clear()
{
    Planner::clear();
    search_.reset();
}

void StateTimeAStar::setup()
{
    Planner::setup();
    if (!dynamic_cast<const ext::StateTimeValidityChecker *>(si_->getStateValidityChecker().get()))
        throw Exception("ST-FE: the validity checker must be a stplan::ext::StateTimeValidityChecker");
}

ompl::base::PlannerStatus StateTimeAStar::solve(const ompl::base::PlannerTerminationCondition &ptc)
{
    checkValidity();
    // Every call is a fresh search from the first valid start, so the input states are read again.
    const PlanningQuery query =
        PlanningQuery::read(getName(), pdef_, si_, pis_, {ompl::base::PlannerStatus::ABORT, /*fromFirstStart=*/true});
    if (query.status != ompl::base::PlannerStatus::UNKNOWN)
        return query.status;
    const ext::StateTimeGoalRegion *goalRegion = query.goal;
    const ext::StateTimeValidityChecker *checker = query.checker.get();
    const ompl::base::State *startState = query.start;

    const auto &environment = *checker->getEnvironment();
    const ext::MovingObstacles &prediction = environment.obstacles();
    const double vMax = si_->getStateSpace()->as<StateTimeSpace>()->getVMax();
    const Eigen::Vector2d goal = goalRegion->getGoalPosition();
    const auto *start = startState->as<StateTimeSpace::StateType>();
    const double t0 = start->time();
    const int sliceCount = static_cast<int>(std::ceil(horizon_ / timeStep_ - 1e-9)) + 1;

    search_ = std::make_unique<Search>();
    search_->si = si_;
    search_->goal = goal;
    auto &nodes = search_->nodes;
    detail::TimedTriangleGraph graph(prediction, environment.boundary(), t0, timeStep_, sliceCount);

    // The motion primitives of PlaceNode; the progress rule is along the query's start-goal line.
    const Eigen::Vector2d startToGoal = goal - start->position();
    std::vector<Primitive> primitives;
    const double pi = std::acos(-1.0);
    for (int j = 0; j < headings_; ++j)
    {
        const double angle = 2.0 * pi * j / headings_;
        const Eigen::Vector2d heading(std::cos(angle), std::sin(angle));
        const double speed = vMax / std::max(std::abs(heading.x()), std::abs(heading.y()));
        const bool progresses = startToGoal.dot(heading) > 1e-12;
        if (!progresses && !allowWait_)
            continue;
        for (int q = 1; q <= durations_; ++q)
            primitives.push_back({heading * speed, maxDuration_ * q / durations_, heading, progresses});
    }
    if (allowWait_)
        for (int q = 1; q <= durations_; ++q)
            primitives.push_back(
                {Eigen::Vector2d::Zero(), maxDuration_ * q / durations_, Eigen::Vector2d::Zero(), false});

    const auto heuristic = [&](const Eigen::Vector2d &p)
    {
        const Eigen::Vector2d d = goal - p;
        return costMode_ == CostMode::TIME ? d.cwiseAbs().maxCoeff() / vMax : d.norm();
    };
    const auto radiusOf = [&](int label)
    { return label >= 0 ? prediction.tracks()[static_cast<std::size_t>(label)].radius() : 0.0; };
    // Edge cost of a step of length d through a gate of width w between two vertices of these radii.
    const auto stepCost = [&](double d, double duration, double width, double radius)
    {
        switch (costMode_)
        {
            case CostMode::TIME:
                return duration;
            case CostMode::NAVI_DISTANCE:
            {
                const double d0 = 2.0 * radius;
                return d > d0 || d0 <= 0.0 ? d : d * (2.0 - d / d0);
            }
            case CostMode::NAVI_GATE:
                break;
        }
        const double d0 = 2.0 * radius;
        return d0 > 0.0 && std::isfinite(width) ? d * std::max(1.0, 2.0 - width / d0) : d;
    };

    using Entry = std::pair<double, int>;  // (f, node)
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    std::unordered_map<std::uint64_t, int> index;
    const auto key = [](int slice, int face)
    { return (static_cast<std::uint64_t>(slice) << 32) | static_cast<std::uint32_t>(face); };

    const int startFace = graph.slice(0).locate(start->position());
    nodes.push_back(
        {start->position(), start->velocity(), t0, 0, startFace, 0.0, heuristic(start->position()), -1, false});
    index[key(0, startFace)] = 0;
    open.push({nodes[0].f, 0});
    int nearest = 0;
    double nearestDistance = (goal - start->position()).norm();

    ompl::base::State *from = si_->allocState();
    ompl::base::State *to = si_->allocState();
    auto *fromState = from->as<StateTimeSpace::StateType>();
    auto *toState = to->as<StateTimeSpace::StateType>();

    int reached = -1;      // a node with an exact direct motion to the goal
    int horizonNode = -1;  // the first node popped at the horizon
    bool timedOut = false;
    std::vector<std::pair<double, int>> order;  // (score, primitive) of one expansion
    order.reserve(primitives.size());

    while (!open.empty())
    {
        if (ptc())
        {
            timedOut = true;
            break;
        }
        const auto [f, n] = open.top();
        open.pop();
        if (nodes[n].closed || f > nodes[n].f)
            continue;
        nodes[n].closed = true;
        const Search::Node node = nodes[n];  // copy: nodes may grow below

        // GoalReached: a straight motion at full admissible speed, checked exactly.
        const Eigen::Vector2d toGoal = goal - node.position;
        const double goalDuration = toGoal.cwiseAbs().maxCoeff() / vMax;
        fromState->set(node.position, node.velocity, node.time);
        if (goalDuration <= 1e-12)
        {
            reached = n;
            search_->goalArrival = node.time;
            break;
        }
        toState->set(goal, toGoal / goalDuration, node.time + goalDuration);
        if (si_->checkMotion(from, to))
        {
            reached = n;
            search_->goalArrival = node.time + goalDuration;
            break;
        }
        if (node.slice >= sliceCount - 1)
        {
            horizonNode = n;
            break;
        }
        if (node.face < 0)
            continue;

        // PlaceNode for the node's own face and each face across an edge.
        const detail::TriangleSlice &slice = graph.slice(node.slice);
        struct Target
        {
            int face;
            double width;
            double radius;
            bool filled;
        };
        std::array<Target, 4> targets;
        int targetCount = 0;
        targets[targetCount++] = {node.face, INF, 0.0, false};
        for (int i = 0; i < 3; ++i)
        {
            const int neighbor = slice.neighbors(node.face)[i];
            if (neighbor < 0)
                continue;
            const auto &labels = slice.vertices(node.face);
            const int a = labels[(i + 1) % 3];
            const int b = labels[(i + 2) % 3];
            const double width = (a < 0 && b < 0) ? INF : slice.gateWidth(node.face, i);
            targets[targetCount++] = {neighbor, width, std::max(radiusOf(a), radiusOf(b)), false};
        }

        const Eigen::Vector2d toGoalUnit = toGoal.normalized();
        order.clear();
        for (std::size_t c = 0; c < primitives.size(); ++c)
        {
            const auto &primitive = primitives[c];
            const double score = toGoalUnit.dot(primitive.heading) + primitive.velocity.norm() * primitive.duration;
            order.emplace_back(-score, static_cast<int>(c));
        }
        std::sort(order.begin(), order.end());

        int unfilled = targetCount;
        for (const auto &[negativeScore, c] : order)
        {
            (void)negativeScore;
            const Primitive &primitive = primitives[static_cast<std::size_t>(c)];
            const Eigen::Vector2d end = node.position + primitive.velocity * primitive.duration;
            const double endTime = node.time + primitive.duration;
            const int endSlice = graph.sliceAt(endTime);
            if (endTime > t0 + (sliceCount - 1) * timeStep_ + 1e-9)
                continue;
            if (!environment.boundary().contains(end))
                continue;
            int target = -1;
            for (int i = 0; i < targetCount && target < 0; ++i)
                if (!targets[i].filled && graph.containsAt(slice.vertices(targets[i].face), endSlice, end))
                    target = i;
            if (target < 0)
                continue;
            toState->set(end, primitive.velocity, endTime);
            if (!si_->checkMotion(from, to))
                continue;
            targets[target].filled = true;
            --unfilled;

            const int endFace = graph.slice(endSlice).locate(end);
            const double step = primitive.velocity.norm() * primitive.duration;
            const double g = node.g + stepCost(step, primitive.duration, targets[target].width, targets[target].radius);
            // Nodes are never moved once created, so that their children's motions stay valid: a better
            // placement for a (slice, face) key is a new node, and the key forgets the old one.
            const auto found = index.find(key(endSlice, endFace));
            if (found != index.end() && nodes[static_cast<std::size_t>(found->second)].g <= g)
                continue;
            const int child = static_cast<int>(nodes.size());
            if (found != index.end())
            {
                nodes[static_cast<std::size_t>(found->second)].closed = true;  // superseded
                found->second = child;
            }
            else
                index.emplace(key(endSlice, endFace), child);
            nodes.push_back({end, primitive.velocity, endTime, endSlice, endFace, g, g + heuristic(end), n, false});
            open.push({nodes.back().f, child});
            const double distance = (goal - end).norm();
            if (distance < nearestDistance)
            {
                nearestDistance = distance;
                nearest = child;
            }
            if (unfilled == 0)
                break;
        }
    }
    si_->freeState(from);
    si_->freeState(to);

    // Back-track to the chosen node; the start keeps the robot's own state.
    const int last = reached >= 0 ? reached : (horizonNode >= 0 ? horizonNode : nearest);
    std::vector<int> chain;
    for (int n = last; n >= 0; n = nodes[static_cast<std::size_t>(n)].parent)
        chain.push_back(n);
    std::reverse(chain.begin(), chain.end());
    auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
    ompl::base::State *state = si_->allocState();
    for (const int n : chain)
    {
        const auto &node = nodes[static_cast<std::size_t>(n)];
        if (n == 0)
            si_->copyState(state, startState);
        else
            state->as<StateTimeSpace::StateType>()->set(node.position, node.velocity, node.time);
        path->append(state);
    }
    if (reached >= 0 && search_->goalArrival > nodes[static_cast<std::size_t>(reached)].time)
    {
        const auto &node = nodes[static_cast<std::size_t>(reached)];
        const Eigen::Vector2d velocity = (goal - node.position) / (search_->goalArrival - node.time);
        state->as<StateTimeSpace::StateType>()->set(goal, velocity, search_->goalArrival);
        path->append(state);
    }
    si_->freeState(state);
    search_->goalNode = reached;

    if (reached >= 0)
    {
        pdef_->addSolutionPath(path, false, 0.0, getName());
        return ompl::base::PlannerStatus::EXACT_SOLUTION;
    }
    const double difference = (goal - nodes[static_cast<std::size_t>(last)].position).norm();
    pdef_->addSolutionPath(path, true, difference, getName());
    OMPL_DEBUG("%s: partial solution (%s) %.3f m from the goal, %zu nodes", getName().c_str(),
               timedOut ? "time out" : (horizonNode >= 0 ? "horizon" : "open list exhausted"), difference,
               nodes.size());
    return ompl::base::PlannerStatus::APPROXIMATE_SOLUTION;
}

void StateTimeAStar::getPlannerData(ompl::base::PlannerData &data) const
{
    Planner::getPlannerData(data);
    if (!search_)
        return;
    auto &states = search_->states;
    const auto &nodes = search_->nodes;
    while (states.size() < nodes.size())
        states.push_back(si_->allocState());
    for (std::size_t i = 0; i < nodes.size(); ++i)
        states[i]->as<StateTimeSpace::StateType>()->set(nodes[i].position, nodes[i].velocity, nodes[i].time);
    for (std::size_t i = 0; i < nodes.size(); ++i)
    {
        const ompl::base::PlannerDataVertex vertex(states[i]);
        if (i == 0)
            data.addStartVertex(vertex);
        else if (static_cast<int>(i) == search_->goalNode)
            data.addGoalVertex(vertex);
        else
            data.addVertex(vertex);
        if (nodes[i].parent >= 0)
            data.addEdge(ompl::base::PlannerDataVertex(states[static_cast<std::size_t>(nodes[i].parent)]), vertex);
    }
}
}  // namespace stplan::planners
