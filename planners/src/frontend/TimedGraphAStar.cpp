#include "frontend/TimedGraphAStar.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace stplan::planners::detail
{
namespace
{
using CostMode = StateTimeAStar::CostMode;

/** h: with the time cost the shortest admissible travel time; otherwise the distance to the goal plus timeWeight
    (m/s) times that travel time. */
double heuristic(CostMode mode, const Eigen::Vector2d &goal, const Eigen::Vector2d &p, double vMax, double timeWeight)
{
    const Eigen::Vector2d d = goal - p;
    const double travelTime = d.cwiseAbs().maxCoeff() / vMax;
    return mode == CostMode::TIME ? travelTime : d.norm() + timeWeight * travelTime;
}

/** The edge cost of a step of length d (m) and duration (s) through a gate of width w (m) between two vertices of
    the larger safe distance radius (m), or (NAVI_CLEARANCE) with least clearance w (m) to obstacles of safe distance
    up to radius: the elapsed time, or NaviCost with d0 = 2 radius, on the gate width, the clearance or the step
    length, plus timeWeight (m/s) times the duration. */
double stepCost(CostMode mode, double d, double duration, double width, double radius, double timeWeight)
{
    if (mode == CostMode::TIME)
        return duration;
    const double d0 = 2.0 * radius;
    double navi = d;
    if (mode == CostMode::NAVI_DISTANCE)
        navi = d > d0 || d0 <= 0.0 ? d : d * (2.0 - d / d0);
    else if (d0 > 0.0 && std::isfinite(width))
        navi = d * std::max(1.0, 2.0 - std::max(0.0, width) / d0);  // a gate's width, or a motion's clearance
    return navi + timeWeight * duration;
}

/** The paper's PlaceNode score: cos(v', p_rg) + |v'| tau, a unitless cosine plus the metres moved. */
double paperScore(const Eigen::Vector2d &toGoalUnit, const TimedGraphAStar::Primitive &primitive)
{
    return toGoalUnit.dot(primitive.heading) + primitive.velocity.norm() * primitive.duration;
}

/** The distance to the goal the primitive's motion gains, m, from distance (m) away along toGoal; of equal gains
    the shorter motion scores higher. */
double progressScore(const Eigen::Vector2d &toGoal, double distance, const TimedGraphAStar::Primitive &primitive)
{
    return distance - (toGoal - primitive.velocity * primitive.duration).norm() - 1e-9 * primitive.duration;
}
}  // namespace

TimedGraphAStar::TimedGraphAStar(const ompl::base::SpaceInformationPtr &si,
                                 const world::DynamicEnvironment &environment, const SearchSettings &settings,
                                 const StateTimeSpace::StateType &start, const Eigen::Vector2d &goal,
                                 std::vector<Primitive> primitives, std::vector<Node> *nodes,
                                 const detail::SliceArchive *archive)
    : si_(si),
      environment_(environment),
      settings_(settings),
      t0_(start.time()),
      goal_(goal),
      primitives_(std::move(primitives)),
      nodes_(*nodes),
      graph_(environment.obstacles(), environment.boundary(), t0_, settings.timeStep, settings.sliceCount),
      from_(si->allocState()),
      to_(si->allocState())
{
    graph_.useArchive(archive);
    const int startFace = graph_.slice(0).locate(start.position());
    nodes_.push_back(
        {start.position(), start.velocity(), t0_, 0, startFace, 0.0, heuristicAt(start.position()), -1, false});
    index_[key(0, startFace)] = 0;
    open_.push({nodes_[0].f, 0});
    nearestDistance_ = (goal_ - start.position()).norm();
    ranked_.reserve(primitives_.size());
    movedTargets_.resize(static_cast<std::size_t>(graph_.sliceCount()));
    locateHints_.assign(movedTargets_.size(), -1);
    unlocated_.assign(movedTargets_.size(), -1);
    located_.assign(movedTargets_.size(), false);
    located_[0] = true;
    for (const auto &track : environment.obstacles().tracks())
        maxRadius_ = std::max(maxRadius_, track.radius());
}

TimedGraphAStar::~TimedGraphAStar()
{
    si_->freeState(from_);
    si_->freeState(to_);
}

TimedGraphAStar::Outcome TimedGraphAStar::run(const ompl::base::PlannerTerminationCondition &ptc)
{
    Outcome outcome;
    while (!open_.empty())
    {
        if (ptc())
        {
            outcome.timedOut = true;
            break;
        }
        const auto [f, n] = open_.top();
        open_.pop();
        if (n < 0)
        {
            // The cheapest way left is a node's direct motion to the goal.
            reachVia(candidates_[static_cast<std::size_t>(-n - 1)], &outcome);
            break;
        }
        if (nodes_[n].closed || f > nodes_[n].f)
            continue;
        nodes_[n].closed = true;
        if (nodes_[n].face == Node::UNLOCATED && nodes_[n].slice < settings_.sliceCount - 1)
            locateSlice(nodes_[n].slice);
        const Node node = nodes_[n];  // copy: nodes may grow below
        fromState()->set(node.position, node.velocity, node.time);
        GoalCandidate direct{n, 0.0, goal_, 0.0};
        if (goalReached(node, &direct.arrival, &direct.point))
        {
            // Under the clearance cost the direct motion may cost more than h: it waits in OPEN at its true
            // cost, and the search goes on. Otherwise f is the whole path's cost, and no open node is cheaper.
            if (settings_.costMode != CostMode::NAVI_CLEARANCE)
            {
                reachVia(direct, &outcome);
                break;
            }
            direct.cost =
                node.g + stepCost(settings_.costMode, (direct.point - node.position).norm(), direct.arrival - node.time,
                                  clearance(node.position, node.time, direct.point, direct.arrival), maxRadius_,
                                  settings_.timeWeight);
            candidates_.push_back(direct);
            open_.push({direct.cost, -static_cast<int>(candidates_.size())});
        }
        if (node.slice >= settings_.sliceCount - 1)
        {
            outcome.horizonNode = n;
            break;
        }
        if (node.face >= 0)
            expand(n, node);
    }
    // Stopped before a complete path was the cheapest entry (time, horizon, OPEN empty): an exact path found
    // on the way still beats a partial one.
    if (outcome.reached < 0 && !candidates_.empty())
    {
        reachVia(*std::min_element(candidates_.begin(), candidates_.end(),
                                   [](const GoalCandidate &a, const GoalCandidate &b) { return a.cost < b.cost; }),
                 &outcome);
    }
    outcome.nearest = nearest_;
    return outcome;
}

std::uint64_t TimedGraphAStar::key(int slice, int face)
{
    return (static_cast<std::uint64_t>(slice) << 32) | static_cast<std::uint32_t>(face);
}

double TimedGraphAStar::heuristicAt(const Eigen::Vector2d &p) const
{
    return settings_.heuristicWeight * heuristic(settings_.costMode, goal_, p, settings_.vMax, settings_.timeWeight);
}

double TimedGraphAStar::clearance(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1, double t1) const
{
    return std::min(environment_.obstacles().minimumClearance(p0, t0, p1, t1),
                    environment_.staticObstacles().minimumClearance(p0, p1));
}

double TimedGraphAStar::radiusOf(int label) const
{
    return label >= 0 ? environment_.obstacles().tracks()[static_cast<std::size_t>(label)].radius() : 0.0;
}

bool TimedGraphAStar::goalReached(const Node &node, double *arrival, Eigen::Vector2d *point)
{
    if (reaches(node, goal_, arrival))
    {
        *point = goal_;
        return true;
    }
    if (settings_.goalReachRadius <= 0.0)
        return false;
    const Eigen::Vector2d toGoal = goal_ - node.position;
    const double distance = toGoal.norm();
    if (distance <= settings_.goalReachRadius)
    {
        *arrival = node.time;
        *point = node.position;
        return true;
    }
    const Eigen::Vector2d edge = goal_ - toGoal * (settings_.goalReachRadius / distance);
    if (!reaches(node, edge, arrival))
        return false;
    *point = edge;
    return true;
}

bool TimedGraphAStar::reaches(const Node &node, const Eigen::Vector2d &target, double *arrival)
{
    const Eigen::Vector2d step = target - node.position;
    const double duration = step.cwiseAbs().maxCoeff() / settings_.vMax;
    if (duration <= 1e-12)
    {
        *arrival = node.time;
        return true;
    }
    toState()->set(target, step / duration, node.time + duration);
    if (!si_->checkMotion(from_, to_))
        return false;
    *arrival = node.time + duration;
    return true;
}

void TimedGraphAStar::expand(int n, const Node &node)
{
    const detail::TriangleSlice &slice = graph_.slice(node.slice);
    ++expansions_;
    Targets targets = placementTargets(node, slice);
    placeNodes(n, node, slice, &targets);
}

TimedGraphAStar::Targets TimedGraphAStar::placementTargets(const Node &node, const detail::TriangleSlice &slice) const
{
    Targets targets;
    targets.faces[targets.count++] = {node.face, INF, 0.0, false};
    for (int i = 0; i < 3; ++i)
    {
        const int neighbor = slice.neighbors(node.face)[i];
        if (neighbor < 0)
            continue;
        const auto &labels = slice.vertices(node.face);
        const int a = labels[(i + 1) % 3];
        const int b = labels[(i + 2) % 3];
        const double width = (a < 0 && b < 0) ? INF : slice.gateWidth(node.face, i);
        targets.faces[targets.count++] = {neighbor, width, std::max(radiusOf(a), radiusOf(b)), false};
    }
    return targets;
}

void TimedGraphAStar::placeNodes(int n, const Node &node, const detail::TriangleSlice &slice, Targets *targets)
{
    const Eigen::Vector2d toGoal = goal_ - node.position;
    const Eigen::Vector2d toGoalUnit = toGoal.normalized();
    const double distance = toGoal.norm();
    const bool paper = settings_.placementScore == PlacementScore::PAPER;
    const double horizonEnd = t0_ + (settings_.sliceCount - 1) * settings_.timeStep + 1e-9;
    ranked_.clear();
    for (std::size_t c = 0; c < primitives_.size(); ++c)
    {
        const Primitive &primitive = primitives_[c];
        const double endTime = node.time + primitive.duration;
        if (endTime > horizonEnd)
            continue;
        const Eigen::Vector2d end = node.position + primitive.velocity * primitive.duration;
        const MovedTargets &moved = movedTargets(slice, *targets, graph_.sliceAt(endTime));
        if (!moved.box.contains(end))
            continue;
        unsigned inside = 0;
        for (int i = 0; i < targets->count; ++i)
            if (moved.faces[static_cast<std::size_t>(i)].contains(end))
                inside |= 1u << static_cast<unsigned>(i);
        if (inside == 0 || !environment_.boundary().contains(end))
            continue;
        const double score = paper ? paperScore(toGoalUnit, primitive) : progressScore(toGoal, distance, primitive);
        ranked_.push_back({-score, static_cast<int>(c), inside});
    }
    std::sort(ranked_.begin(), ranked_.end(),
              [](const Candidate &a, const Candidate &b) {
                  return a.negativeScore < b.negativeScore ||
                         (a.negativeScore == b.negativeScore && a.primitive < b.primitive);
              });
    int unfilled = targets->count;
    for (const Candidate &candidate : ranked_)
    {
        int target = -1;
        for (int i = 0; i < targets->count && target < 0; ++i)
            if (!targets->faces[static_cast<std::size_t>(i)].filled && (candidate.targets >> i & 1u) != 0)
                target = i;
        if (target < 0)
            continue;
        const Primitive &primitive = primitives_[static_cast<std::size_t>(candidate.primitive)];
        const double endTime = node.time + primitive.duration;
        const Landing landing{node.position + primitive.velocity * primitive.duration, endTime,
                              graph_.sliceAt(endTime)};
        toState()->set(landing.position, primitive.velocity, landing.time);
        if (!si_->checkMotion(from_, to_))
            continue;
        targets->faces[static_cast<std::size_t>(target)].filled = true;
        --unfilled;
        if (addChild(n, node, primitive, landing, targets->faces[static_cast<std::size_t>(target)]) && unfilled == 0)
            break;
    }
}

const TimedGraphAStar::MovedTargets &TimedGraphAStar::movedTargets(const detail::TriangleSlice &slice,
                                                                   const Targets &targets, int k)
{
    MovedTargets &moved = movedTargets_[static_cast<std::size_t>(k)];
    if (moved.expansion == expansions_)
        return moved;
    moved.expansion = expansions_;
    moved.box = Box();
    for (int i = 0; i < targets.count; ++i)
    {
        auto &face = moved.faces[static_cast<std::size_t>(i)];
        face = graph_.movedFace(slice.vertices(targets.faces[static_cast<std::size_t>(i)].face), k);
        if (!face.valid)
            continue;
        for (const auto &corner : face.corner)
        {
            moved.box.lower = moved.box.lower.cwiseMin(corner);
            moved.box.upper = moved.box.upper.cwiseMax(corner);
        }
    }
    if (moved.box.lower.x() <= moved.box.upper.x())
    {
        const double margin = 1e-6 * (1.0 + (moved.box.upper - moved.box.lower).cwiseAbs().maxCoeff());
        moved.box.lower -= Eigen::Vector2d::Constant(margin);
        moved.box.upper += Eigen::Vector2d::Constant(margin);
    }
    return moved;
}

bool TimedGraphAStar::addChild(int n, const Node &node, const Primitive &primitive, const Landing &landing,
                               const Target &target)
{
    const double step = primitive.velocity.norm() * primitive.duration;
    const bool byClearance = settings_.costMode == CostMode::NAVI_CLEARANCE;
    const double g = node.g + stepCost(settings_.costMode, step, primitive.duration,
                                       byClearance ? clearance(node.position, node.time, landing.position, landing.time)
                                                   : target.width,
                                       byClearance ? maxRadius_ : target.radius, settings_.timeWeight);
    const auto k = static_cast<std::size_t>(landing.slice);
    if (!located_[k] && unlocated_[k] < 0)
    {
        // The first node in a slice that is not located yet: nothing to compare it with, so its face (and the
        // slice itself) can wait until it is expanded or another node lands in the slice. Most slices that
        // nodes land in are never expanded.
        unlocated_[k] = pushNode({landing.position, primitive.velocity, landing.time, landing.slice, Node::UNLOCATED, g,
                                  g + heuristicAt(landing.position), n, false});
        return true;
    }
    if (!located_[k])
        locateSlice(landing.slice);
    const int endFace = locate(landing.slice, landing.position);
    const auto found = index_.find(key(landing.slice, endFace));
    if (found != index_.end() && nodes_[static_cast<std::size_t>(found->second)].g <= g)
        return false;
    const int child = static_cast<int>(nodes_.size());
    if (found != index_.end())
    {
        nodes_[static_cast<std::size_t>(found->second)].closed = true;  // superseded
        found->second = child;
    }
    else
        index_.emplace(key(landing.slice, endFace), child);
    pushNode({landing.position, primitive.velocity, landing.time, landing.slice, endFace, g,
              g + heuristicAt(landing.position), n, false});
    return true;
}

int TimedGraphAStar::pushNode(const Node &node)
{
    const int child = static_cast<int>(nodes_.size());
    nodes_.push_back(node);
    open_.push({node.f, child});
    const double distance = (goal_ - node.position).norm();
    if (distance < nearestDistance_)
    {
        nearestDistance_ = distance;
        nearest_ = child;
    }
    return child;
}

int TimedGraphAStar::locate(int k, const Eigen::Vector2d &p)
{
    int &hint = locateHints_[static_cast<std::size_t>(k)];
    hint = graph_.slice(k).locate(p, hint);
    return hint;
}

void TimedGraphAStar::locateSlice(int k)
{
    const auto slot = static_cast<std::size_t>(k);
    located_[slot] = true;
    const int waiting = unlocated_[slot];
    unlocated_[slot] = -1;
    if (waiting < 0)
        return;
    Node &node = nodes_[static_cast<std::size_t>(waiting)];
    node.face = locate(k, node.position);
    index_.emplace(key(k, node.face), waiting);
}

void TimedGraphAStar::reachVia(const GoalCandidate &candidate, Outcome *outcome)
{
    outcome->reached = candidate.node;
    outcome->goalArrival = candidate.arrival;
    outcome->goalPoint = candidate.point;
}
}  // namespace stplan::planners::detail
