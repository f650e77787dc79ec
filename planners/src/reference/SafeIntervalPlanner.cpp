#include "stplan/planners/reference/SafeIntervalPlanner.h"

#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <unordered_map>
#include <vector>

#include "SearchTreeData.h"
#include "reference/StraightMotionCheck.h"
#include "stplan/planners/PlanningQuery.h"
#include "stplan/planners/reference/SafeIntervals.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/DynamicEnvironment.h"
#include "stplan/world/Exception.h"

namespace stplan::planners
{
using spaces::StateTimeSpace;

namespace
{
constexpr double INF = std::numeric_limits<double>::infinity();
/** The point indices of the start and of the goal position; lattice points follow. */
constexpr int START_POINT = 0;
constexpr int GOAL_POINT = 1;
/** How closely the earliest clear departure is bisected for, s. */
constexpr double DEPARTURE_TOLERANCE = 1e-4;
/** The most departures tried per (move, safe interval): the step widens to keep within it. */
constexpr double MAX_DEPARTURES = 10000.0;
/** Departures tried between two looks at the termination condition (a power of two). */
constexpr std::size_t DEPARTURES_PER_CHECK = 64;
/** Arrival times this close are equal (and the shorter path is kept), s. */
constexpr double ARRIVAL_TIE = 1e-9;

/** A lattice point (or the goal position) with its safe intervals and the earliest arrival found in each. */
struct Point
{
    Eigen::Vector2d position;
    /** Its lattice index (the goal position's is unused). */
    Eigen::Vector2i index;
    std::vector<TimeInterval> intervals;
    /** The node of the earliest arrival in each interval (of equal arrivals the shortest path), or -1. */
    std::vector<int> bestNode;
};

/** A search node: arrival at a point within one of its safe intervals, by waiting at the parent's point until
    departure and then moving straight. */
struct Node
{
    int point;
    int interval;
    double arrival;
    double departure;
    int parent;
    /** Length of the path from the start, m: of equal arrivals the shorter path is kept. */
    double length;
};

struct OpenEntry
{
    double f;
    double arrival;
    int node;
    /** Lowest f first; of equal f the later arrival (the deeper node) first. */
    bool operator>(const OpenEntry &other) const { return f != other.f ? f > other.f : arrival < other.arrival; }
};

/** Lattice offsets of the neighbours of a point. */
std::vector<Eigen::Vector2i> neighbourOffsets(int connectivity)
{
    std::vector<Eigen::Vector2i> offsets{{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    if (connectivity >= 8)
        offsets.insert(offsets.end(), {{1, 1}, {1, -1}, {-1, 1}, {-1, -1}});
    if (connectivity >= 16)
        offsets.insert(offsets.end(), {{2, 1}, {2, -1}, {-2, 1}, {-2, -1}, {1, 2}, {1, -2}, {-1, 2}, {-1, -2}});
    return offsets;
}

double chebyshev(const Eigen::Vector2d &a, const Eigen::Vector2d &b)
{
    return (a - b).cwiseAbs().maxCoeff();
}

std::uint64_t latticeKey(const Eigen::Vector2i &index)
{
    // Two's-complement bits of each index, side by side (shifting an unsigned value: no sign bits to shift).
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(index.x())) << 32) |
           static_cast<std::uint64_t>(static_cast<std::uint32_t>(index.y()));
}

const std::vector<std::string> GOAL_REACHES{"point", "disc"};

/** The points and nodes of one planning call. */
struct SearchGraph
{
    std::vector<Point> points;
    std::unordered_map<std::uint64_t, int> pointOfKey;
    std::vector<Node> nodes;
    int goalNode{-1};
    std::size_t checkedMotions{0};

    const Point &pointOf(const Node &node) const { return points[static_cast<std::size_t>(node.point)]; }
    /** The velocity of the move that arrives at node (zero at the start). */
    Eigen::Vector2d arrivalVelocity(const Node &node) const
    {
        if (node.parent < 0)
            return Eigen::Vector2d::Zero();
        const Node &parent = nodes[static_cast<std::size_t>(node.parent)];
        return (pointOf(node).position - pointOf(parent).position) / (node.arrival - node.departure);
    }
};
}  // namespace

/** The state of one planning call, kept for getPlannerData, with the states getPlannerData shows it in. */
struct SafeIntervalPlanner::Search : SearchGraph
{
    ompl::base::SpaceInformationPtr si;
    mutable std::vector<ompl::base::State *> states;

    ~Search()
    {
        for (auto *s : states)
            si->freeState(s);
    }
};

SafeIntervalPlanner::SafeIntervalPlanner(const ompl::base::SpaceInformationPtr &si) : ompl::base::Planner(si, "SIPP")
{
    if (!dynamic_cast<const StateTimeSpace *>(si->getStateSpace().get()))
        throw world::Exception("SIPP: the state space must be a stplan::spaces::StateTimeSpace");
    specs_.approximateSolutions = true;
    specs_.directed = true;
    declareParam<double>("resolution", this, &SafeIntervalPlanner::setResolution, &SafeIntervalPlanner::getResolution,
                         "0.01:0.01:1.0");
    declareParam<int>("connectivity", this, &SafeIntervalPlanner::setConnectivity,
                      &SafeIntervalPlanner::getConnectivity, "4,8,16");
    declareParam<double>("horizon", this, &SafeIntervalPlanner::setHorizon, &SafeIntervalPlanner::getHorizon,
                         "0.0:0.5:3600.0");
    declareParam<double>("departure_step", this, &SafeIntervalPlanner::setDepartureStep,
                         &SafeIntervalPlanner::getDepartureStep, "0.001:0.001:1.0");
    declareParam<double>("heuristic_weight", this, &SafeIntervalPlanner::setHeuristicWeight,
                         &SafeIntervalPlanner::getHeuristicWeight, "1.0:0.1:5.0");
    declareParam<std::string>("goal_reach", this, &SafeIntervalPlanner::setGoalReach,
                              &SafeIntervalPlanner::getGoalReach, "point,disc");
}

SafeIntervalPlanner::~SafeIntervalPlanner() = default;

void SafeIntervalPlanner::setResolution(double resolution)
{
    if (!(resolution >= 0.01 && resolution <= 1.0))
        throw world::Exception("SIPP: resolution must be in [0.01, 1] m");
    resolution_ = resolution;
}

void SafeIntervalPlanner::setConnectivity(int connectivity)
{
    if (connectivity != 4 && connectivity != 8 && connectivity != 16)
        throw world::Exception("SIPP: connectivity must be 4, 8 or 16");
    connectivity_ = connectivity;
}

void SafeIntervalPlanner::setHorizon(double horizon)
{
    if (!(horizon >= 0.0 && horizon <= 3600.0))
        throw world::Exception("SIPP: horizon must be in [0, 3600] s");
    horizon_ = horizon;
}

void SafeIntervalPlanner::setDepartureStep(double step)
{
    if (!(step >= 0.001 && step <= 1.0))
        throw world::Exception("SIPP: departure_step must be in [0.001, 1] s");
    departureStep_ = step;
}

void SafeIntervalPlanner::setHeuristicWeight(double weight)
{
    if (!(weight >= 1.0 && weight <= 5.0))
        throw world::Exception("SIPP: heuristic_weight must be in [1, 5]");
    heuristicWeight_ = weight;
}

void SafeIntervalPlanner::setGoalReach(const std::string &reach)
{
    const auto it = std::find(GOAL_REACHES.begin(), GOAL_REACHES.end(), reach);
    if (it == GOAL_REACHES.end())
        throw world::Exception("SIPP: goal_reach must be \"point\" or \"disc\", not \"" + reach + "\"");
    goalReachDisc_ = it != GOAL_REACHES.begin();
}

std::string SafeIntervalPlanner::getGoalReach() const
{
    return GOAL_REACHES[goalReachDisc_ ? 1 : 0];
}

std::size_t SafeIntervalPlanner::getNodeCount() const
{
    return search_ ? search_->nodes.size() : 0;
}

std::size_t SafeIntervalPlanner::getPointCount() const
{
    return search_ ? search_->points.size() : 0;
}

std::size_t SafeIntervalPlanner::getCheckedMotionCount() const
{
    return search_ ? search_->checkedMotions : 0;
}

void SafeIntervalPlanner::clear()
{
    Planner::clear();
    search_.reset();
}

void SafeIntervalPlanner::setup()
{
    Planner::setup();
    PlanningQuery::requireChecker(*this);
}

namespace
{
/** One planning call's search over the search graph: the query, the open list, and what the search has found so
    far. The steps keep the original order of validity checks and of nodes created. */
struct SippSolve
{
    const world::DynamicEnvironment &environment;
    SearchGraph &search;
    const ompl::base::PlannerTerminationCondition &ptc;
    const double resolution;
    const double departureStep;
    const double heuristicWeight;
    const bool goalReachDisc;
    const double vMax;
    const Eigen::Vector2d origin;
    const double t0;
    const Eigen::Vector2d goal;
    const double threshold;
    const double horizonEnd;
    const double intervalEnd;
    detail::StraightMotionCheck check;
    std::priority_queue<OpenEntry, std::vector<OpenEntry>, std::greater<>> open;
    int nearest{0};
    double nearestDistance{0.0};
    int horizonNode{-1};
    bool timedOut{false};
    std::size_t departuresTried{0};

    SippSolve(const world::DynamicEnvironment &environment_, SearchGraph &search_,
              const ompl::base::PlannerTerminationCondition &ptc_, double resolution_, double departureStep_,
              double heuristicWeight_, bool goalReachDisc_, double vMax_, const Eigen::Vector2d &origin_, double t0_,
              const Eigen::Vector2d &goal_, double threshold_, double horizonEnd_, double intervalEnd_,
              const ompl::base::SpaceInformationPtr &si)
        : environment(environment_),
          search(search_),
          ptc(ptc_),
          resolution(resolution_),
          departureStep(departureStep_),
          heuristicWeight(heuristicWeight_),
          goalReachDisc(goalReachDisc_),
          vMax(vMax_),
          origin(origin_),
          t0(t0_),
          goal(goal_),
          threshold(threshold_),
          horizonEnd(horizonEnd_),
          intervalEnd(intervalEnd_),
          check(si)
    {
    }

    bool motionValid(const Eigen::Vector2d &p0, double ta, const Eigen::Vector2d &p1, double tb)
    {
        return check.motion(p0, ta, p1, tb);
    }

    /** Adds the point p with lattice index `index`, with its safe intervals if it lies clear inside the boundary;
        returns its point index. */
    int addPoint(const Eigen::Vector2d &p, const Eigen::Vector2i &index)
    {
        Point point{p, index, {}, {}};
        if (environment.boundary().contains(p) && environment.staticObstacles().isClear(p))
            point.intervals = safeIntervals(environment.obstacles(), p, t0, intervalEnd);
        point.bestNode.assign(point.intervals.size(), -1);
        search.points.push_back(std::move(point));
        return static_cast<int>(search.points.size()) - 1;
    }

    bool isGoal(int point) const
    {
        return point == GOAL_POINT ||
               (goalReachDisc && (search.points[static_cast<std::size_t>(point)].position - goal).norm() <= threshold);
    }

    double heuristic(const Eigen::Vector2d &p) const
    {
        const double distance = chebyshev(p, goal) - (goalReachDisc ? threshold : 0.0);
        return heuristicWeight * std::max(distance, 0.0) / vMax;
    }

    /** The start node, in the start's own interval: the one holding t0 (the start is valid, so one does, up to
        rounding at its ends; otherwise an interval [t0, t0] is made for it). */
    void addStartNode()
    {
        Point &startPoint = search.points[START_POINT];
        int startInterval = -1;
        for (std::size_t k = 0; k < startPoint.intervals.size(); ++k)
            if (startPoint.intervals[k].begin <= t0 + 1e-9 && startPoint.intervals[k].end >= t0)
                startInterval = static_cast<int>(k);
        if (startInterval < 0)
        {
            startPoint.intervals.insert(startPoint.intervals.begin(), TimeInterval{t0, t0});
            startPoint.bestNode.insert(startPoint.bestNode.begin(), -1);
            startInterval = 0;
        }
        startPoint.bestNode[static_cast<std::size_t>(startInterval)] = 0;
        search.nodes.push_back(Node{START_POINT, startInterval, t0, t0, -1, 0.0});
    }

    /** The start and goal points, the start node, open; the start is the nearest node to the goal so far. */
    void addStartAndGoal()
    {
        addPoint(origin, {0, 0});
        search.pointOfKey.emplace(latticeKey({0, 0}), START_POINT);
        addPoint(goal, {0, 0});
        addStartNode();
        open.push({t0 + heuristic(origin), t0, 0});
        nearestDistance = (origin - goal).norm();
    }

    /** The point of a lattice index, added on first use. */
    int pointAt(const Eigen::Vector2i &index)
    {
        const auto found = search.pointOfKey.find(latticeKey(index));
        if (found != search.pointOfKey.end())
            return found->second;
        const int point = addPoint(origin + resolution * index.cast<double>(), index);
        search.pointOfKey.emplace(latticeKey(index), point);
        return point;
    }

    /** The node arriving at point v in its interval k from node n, made the interval's best and opened; the
        nearest node to the goal is updated. */
    void addNode(int n, int v, std::size_t k, double arrival, double departure, double length)
    {
        const Eigen::Vector2d pv = search.points[static_cast<std::size_t>(v)].position;
        search.nodes.push_back(Node{v, static_cast<int>(k), arrival, departure, n, length});
        const int created = static_cast<int>(search.nodes.size()) - 1;
        search.points[static_cast<std::size_t>(v)].bestNode[k] = created;
        open.push({arrival + heuristic(pv), arrival, created});
        const double distance = (pv - goal).norm();
        if (distance < nearestDistance)
        {
            nearestDistance = distance;
            nearest = created;
        }
    }

    /** The earliest clear departure between a blocked one `blocked` and a clear one `departure`, bisected for to
        DEPARTURE_TOLERANCE, each candidate checked exactly (none when `blocked` is -inf). */
    double earliestClearDeparture(const Eigen::Vector2d &pu, const Eigen::Vector2d &pv, double duration, double blocked,
                                  double departure)
    {
        for (double lo = blocked; std::isfinite(lo) && departure - lo > DEPARTURE_TOLERANCE;)
        {
            const double mid = 0.5 * (lo + departure);
            if (motionValid(pu, mid, pv, mid + duration))
                departure = mid;
            else
                lo = mid;
        }
        return departure;
    }

    /** The move from node n (at pu, leaving by departureEnd) to point v's safe interval k: departures are tried
        from the earliest, spaced out, and the first clear one (bisected back towards the last blocked one) makes a
        node if it arrives earlier, or as early by a shorter path, than the interval's best. Sets timedOut when the
        termination condition says so. */
    void departInto(int n, const Node &node, const Eigen::Vector2d &pu, double departureEnd, int v, std::size_t k,
                    double duration)
    {
        const Eigen::Vector2d pv = search.points[static_cast<std::size_t>(v)].position;
        const TimeInterval interval = search.points[static_cast<std::size_t>(v)].intervals[k];
        // Departures later than this arrive too late for the interval, or no earlier than a node found before.
        const int best = search.points[static_cast<std::size_t>(v)].bestNode[k];
        const double bestArrival = best < 0 ? INF : search.nodes[static_cast<std::size_t>(best)].arrival;
        const double bestLength = best < 0 ? INF : search.nodes[static_cast<std::size_t>(best)].length;
        const double length = node.length + (pv - pu).norm();
        const double latestDeparture =
            std::min({departureEnd, interval.end - duration, bestArrival - duration + ARRIVAL_TIE});
        const double first = std::max(node.arrival, interval.begin - duration);
        if (first > latestDeparture)
            return;
        double blocked = -INF;  // the latest departure found blocked
        const double departureSpacing = std::max(departureStep, (latestDeparture - first) / MAX_DEPARTURES);
        for (int step = 0;; ++step)
        {
            if ((++departuresTried & (DEPARTURES_PER_CHECK - 1)) == 0 && ptc())
            {
                timedOut = true;
                return;
            }
            double departure = std::min(first + step * departureSpacing, latestDeparture);
            if (motionValid(pu, departure, pv, departure + duration))
            {
                departure = earliestClearDeparture(pu, pv, duration, blocked, departure);
                const double arrival = departure + duration;
                if (!(arrival < bestArrival - ARRIVAL_TIE || length < bestLength - ARRIVAL_TIE))
                    return;
                // The wait before it lies in n's safe interval; it is checked all the same, as everything
                // reported is.
                if (departure > node.arrival && !motionValid(pu, node.arrival, pu, departure))
                    return;
                addNode(n, v, k, arrival, departure, length);
                return;
            }
            if (departure >= latestDeparture)
                return;
            blocked = departure;
        }
    }

    /** Moves from node n's point to point v, leaving within n's interval: one new node per safe interval of v that
        a move reaches earlier than any found before. */
    void expandTo(int n, int v)
    {
        if (timedOut)
            return;
        const Node node = search.nodes[static_cast<std::size_t>(n)];
        const Eigen::Vector2d pu = search.points[static_cast<std::size_t>(node.point)].position;
        const double departureEnd = std::min(
            search.points[static_cast<std::size_t>(node.point)].intervals[static_cast<std::size_t>(node.interval)].end,
            horizonEnd);
        const Eigen::Vector2d pv = search.points[static_cast<std::size_t>(v)].position;
        const double duration = chebyshev(pu, pv) / vMax;
        if (!(duration > 0.0))
            return;
        const std::size_t intervalCount = search.points[static_cast<std::size_t>(v)].intervals.size();
        for (std::size_t k = 0; k < intervalCount; ++k)
        {
            const TimeInterval interval = search.points[static_cast<std::size_t>(v)].intervals[k];
            const double earliest = std::max(node.arrival + duration, interval.begin);
            if (earliest - duration > departureEnd)
                break;  // later intervals begin later still
            if (earliest > interval.end)
                continue;
            departInto(n, node, pu, departureEnd, v, k, duration);
            if (timedOut)
                return;
        }
    }

    /** The A* loop over the open list; returns the goal node reached, or -1 (then horizonNode, timedOut or an empty
        open list say why). */
    int explore(const std::vector<Eigen::Vector2i> &offsets)
    {
        std::size_t pops = 0;
        while (!open.empty())
        {
            if (timedOut || ((++pops & 15u) == 0 && ptc()))
            {
                timedOut = true;
                break;
            }
            const OpenEntry entry = open.top();
            open.pop();
            const Node node = search.nodes[static_cast<std::size_t>(entry.node)];
            if (entry.node !=
                search.points[static_cast<std::size_t>(node.point)].bestNode[static_cast<std::size_t>(node.interval)])
                continue;  // its interval has been reached earlier (or as early by a shorter path) since
            if (isGoal(node.point))
                return entry.node;
            if (node.arrival > horizonEnd)
            {
                horizonNode = entry.node;
                break;
            }
            if (node.point == GOAL_POINT)
                continue;
            const Eigen::Vector2i index = search.pointOf(node).index;
            for (const Eigen::Vector2i &offset : offsets)
                expandTo(entry.node, pointAt(index + offset));
            if (chebyshev(search.points[static_cast<std::size_t>(node.point)].position, goal) <= resolution + 1e-9)
                expandTo(entry.node, GOAL_POINT);
        }
        return -1;
    }
};

/** The path from the start to node `last`: for each node, the wait at its parent's point (if any) and the move. */
ompl::geometric::PathGeometricPtr nodePath(const ompl::base::SpaceInformationPtr &si, const ompl::base::State *start,
                                           const SearchGraph &search, int last)
{
    std::vector<int> chain;
    for (int n = last; n >= 0; n = search.nodes[static_cast<std::size_t>(n)].parent)
        chain.push_back(n);
    std::reverse(chain.begin(), chain.end());
    auto path = std::make_shared<ompl::geometric::PathGeometric>(si, start);
    ompl::base::State *state = si->allocState();
    for (std::size_t c = 1; c < chain.size(); ++c)
    {
        const Node &node = search.nodes[static_cast<std::size_t>(chain[c])];
        const Node &parent = search.nodes[static_cast<std::size_t>(node.parent)];
        if (node.departure > parent.arrival)
        {
            state->as<StateTimeSpace::StateType>()->set(search.pointOf(parent).position, Eigen::Vector2d::Zero(),
                                                        node.departure);
            path->append(state);
        }
        state->as<StateTimeSpace::StateType>()->set(search.pointOf(node).position, search.arrivalVelocity(node),
                                                    node.arrival);
        path->append(state);
    }
    si->freeState(state);
    return path;
}
}  // namespace

ompl::base::PlannerStatus SafeIntervalPlanner::solve(const ompl::base::PlannerTerminationCondition &ptc)
{
    const PlanningQuery query =
        PlanningQuery::read(*this, pis_, {ompl::base::PlannerStatus::ABORT, /*fromFirstStart=*/true});
    if (query.status != ompl::base::PlannerStatus::UNKNOWN)
        return query.status;

    const world::DynamicEnvironment &environment = *query.checker->getEnvironment();
    const double vMax = si_->getStateSpace()->as<StateTimeSpace>()->getVMax();
    const auto *start = query.start->as<StateTimeSpace::StateType>();
    const Eigen::Vector2d origin = start->position();
    const double t0 = start->time();
    const Eigen::Vector2d goal = query.goal->getGoalPosition();
    const double threshold = query.goal->getThreshold();
    // By default the search reaches as far as the state space's time window.
    const double horizonEnd =
        horizon_ > 0.0 ? t0 + horizon_ : std::max(si_->getStateSpace()->as<StateTimeSpace>()->getTimeMax(), t0);
    const std::vector<Eigen::Vector2i> offsets = neighbourOffsets(connectivity_);
    // The longest move, s: safe intervals are computed up to the latest arrival the search can make.
    const double longestMove = (connectivity_ >= 16 ? 2.0 : 1.0) * resolution_ / vMax;
    const double intervalEnd = horizonEnd + longestMove + 1.0;

    search_ = std::make_unique<Search>();
    Search &search = *search_;
    search.si = si_;
    if ((origin - goal).norm() <= 1e-12)
    {
        // Already at the goal position: the start itself is the solution.
        pdef_->addSolutionPath(std::make_shared<ompl::geometric::PathGeometric>(si_, query.start), false, 0.0,
                               getName());
        return ompl::base::PlannerStatus::EXACT_SOLUTION;
    }

    SippSolve run(environment, search, ptc, resolution_, departureStep_, heuristicWeight_, goalReachDisc_, vMax, origin,
                  t0, goal, threshold, horizonEnd, intervalEnd, si_);
    run.addStartAndGoal();

    const int reached = run.explore(offsets);
    search.checkedMotions = run.check.motionCount();
    search.goalNode = reached;

    const int last = reached >= 0 ? reached : (run.horizonNode >= 0 ? run.horizonNode : run.nearest);
    auto path = nodePath(si_, query.start, search, last);

    const Node &end = search.nodes[static_cast<std::size_t>(last)];
    const double difference = (search.points[static_cast<std::size_t>(end.point)].position - goal).norm();
    if (reached >= 0)
    {
        pdef_->addSolutionPath(path, false, 0.0, getName());
        return ompl::base::PlannerStatus::EXACT_SOLUTION;
    }
    pdef_->addSolutionPath(path, true, difference, getName());
    OMPL_DEBUG("%s: partial solution (%s) %.3f m from the goal, %zu nodes", getName().c_str(),
               run.timedOut ? "time out" : (run.horizonNode >= 0 ? "horizon" : "no nodes left"), difference,
               search.nodes.size());
    return ompl::base::PlannerStatus::APPROXIMATE_SOLUTION;
}

void SafeIntervalPlanner::getPlannerData(ompl::base::PlannerData &data) const
{
    Planner::getPlannerData(data);
    if (!search_)
        return;
    auto &states = search_->states;
    const auto &nodes = search_->nodes;
    while (states.size() < nodes.size())
        states.push_back(si_->allocState());
    for (std::size_t i = 0; i < nodes.size(); ++i)
        states[i]->as<StateTimeSpace::StateType>()->set(search_->pointOf(nodes[i]).position,
                                                        search_->arrivalVelocity(nodes[i]), nodes[i].arrival);
    detail::addSearchTree(data, states, search_->goalNode, [&](std::size_t i) { return nodes[i].parent; });
}
}  // namespace stplan::planners
