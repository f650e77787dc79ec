#include "stplan/planners/StateTimeAStar.h"

#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <string>
#include <unordered_map>
#include <utility>

#include "SearchTreeData.h"
#include "TimedTriangleGraph.h"
#include "stplan/ompl_ext/StateTimeValidityChecker.h"
#include "stplan/planners/PlanningQuery.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace stplan::planners
{
using spaces::StateTimeSpace;

namespace
{
constexpr double INF = std::numeric_limits<double>::infinity();
/** With goal_reach = disc, GoalReached may aim for the disc of this fraction of the goal tolerance around the goal
    (well inside the tolerance, so that the closed loop's own goal test is met with room to spare). */
constexpr double GOAL_REACH_FRACTION = 0.5;
using CostMode = StateTimeAStar::CostMode;
using PlacementScore = StateTimeAStar::PlacementScore;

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

/** A search node: one (slice, face) pair of the timed triangle graph, holding a state. */
struct Node
{
    /** face while the node's slice is not yet located (TimedGraphAStar::locateSlice). */
    static constexpr int UNLOCATED = -2;

    Eigen::Vector2d position;
    /** The velocity with which the node is reached (the robot's current velocity for the start). */
    Eigen::Vector2d velocity;
    double time;
    int slice;
    /** The face of the slice the node lies in; -1 outside the hull, UNLOCATED until its slice is located. */
    int face;
    double g;
    double f;
    int parent;
    bool closed;
};

/** The motion primitives of PlaceNode: P headings, each at `speeds` speeds (full speed, vMax on the longer axis,
    times k / speeds, k = speeds..1), times Q durations up to maxDuration, then Q waits when allowed. Without waits,
    only the headings that make progress along the query's start-goal line are kept. */
std::vector<Primitive> motionPrimitives(int headings, int speeds, int durations, double maxDuration, bool allowWait,
                                        double vMax, const Eigen::Vector2d &startToGoal)
{
    std::vector<Primitive> primitives;
    const double pi = std::acos(-1.0);
    for (int j = 0; j < headings; ++j)
    {
        const double angle = 2.0 * pi * j / headings;
        const Eigen::Vector2d heading(std::cos(angle), std::sin(angle));
        const double fullSpeed = vMax / std::max(std::abs(heading.x()), std::abs(heading.y()));
        const bool progresses = startToGoal.dot(heading) > 1e-12;
        if (!progresses && !allowWait)
            continue;
        for (int k = speeds; k >= 1; --k)
            for (int q = 1; q <= durations; ++q)
                primitives.push_back(
                    {heading * (fullSpeed * k / speeds), maxDuration * q / durations, heading, progresses});
    }
    if (allowWait)
        for (int q = 1; q <= durations; ++q)
            primitives.push_back(
                {Eigen::Vector2d::Zero(), maxDuration * q / durations, Eigen::Vector2d::Zero(), false});
    return primitives;
}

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
double paperScore(const Eigen::Vector2d &toGoalUnit, const Primitive &primitive)
{
    return toGoalUnit.dot(primitive.heading) + primitive.velocity.norm() * primitive.duration;
}

/** The distance to the goal the primitive's motion gains, m, from distance (m) away along toGoal; of equal gains
    the shorter motion scores higher. */
double progressScore(const Eigen::Vector2d &toGoal, double distance, const Primitive &primitive)
{
    return distance - (toGoal - primitive.velocity * primitive.duration).norm() - 1e-9 * primitive.duration;
}

/** The values of a string parameter and what each stands for. */
template <typename T, std::size_t N>
using Choices = std::array<std::pair<const char *, T>, N>;

const Choices<CostMode, 4> COST_MODES{{{"navi_gate", CostMode::NAVI_GATE},
                                       {"navi_distance", CostMode::NAVI_DISTANCE},
                                       {"navi_clearance", CostMode::NAVI_CLEARANCE},
                                       {"time", CostMode::TIME}}};
const Choices<PlacementScore, 2> PLACEMENT_SCORES{
    {{"paper", PlacementScore::PAPER}, {"progress", PlacementScore::PROGRESS}}};
/** goal_reach: whether GoalReached may aim at the goal disc. */
const Choices<bool, 2> GOAL_REACHES{{{"point", false}, {"disc", true}}};

/** The value text names among choices; throws stplan::world::Exception "ST-FE: PARAMETER must be A, B or C, not TEXT".
 */
template <typename T, std::size_t N>
T parseChoice(const char *parameter, const std::string &text, const Choices<T, N> &choices)
{
    std::string names;
    for (std::size_t i = 0; i < N; ++i)
    {
        if (text == choices[i].first)
            return choices[i].second;
        names += (i == 0 ? "" : (i + 1 == N ? " or " : ", ")) + std::string(choices[i].first);
    }
    throw world::Exception(std::string("ST-FE: ") + parameter + " must be " + names + ", not " + text);
}

/** The name of value among choices. */
template <typename T, std::size_t N>
std::string choiceName(T value, const Choices<T, N> &choices)
{
    for (const auto &[name, v] : choices)
        if (v == value)
            return name;
    return choices[0].first;
}

/** The settings of one search. */
struct SearchSettings
{
    double vMax;
    double timeStep;
    int sliceCount;
    CostMode costMode;
    PlacementScore placementScore;
    /** Cost of every second a step takes, added to the step cost in the NaviCost modes, m/s (0: the paper's). */
    double timeWeight;
    /** Radius of the disc around the goal that GoalReached may aim for when the goal point itself is blocked, m
        (0: the goal point only). */
    double goalReachRadius;
    /** The factor on h in f = g + w h (1: A*; above 1 a weighted search, at most w times the cheapest). */
    double heuristicWeight;
};

/** One planning call's A* over the timed triangle graph (Alg. 1), from the start node (slice 0) until GoalReached,
    the horizon, OPEN running out or the termination condition. Nodes are (slice, face) pairs, at most one per key. */
class TimedGraphAStar
{
public:
    /** \brief How the search ended: the node it ends at and why. */
    struct Outcome
    {
        /** A node with an exact direct motion to the goal, or -1. */
        int reached{-1};
        /** When the direct motion from reached arrives at the goal, s. */
        double goalArrival{0.0};
        /** Where it arrives: the goal, or a point of the goal-reach disc. */
        Eigen::Vector2d goalPoint{0.0, 0.0};
        /** The first node popped at the horizon, or -1. */
        int horizonNode{-1};
        /** The node nearest the goal. */
        int nearest{0};
        /** Whether the termination condition stopped the search. */
        bool timedOut{false};

        /** The node the path ends at. */
        int last() const { return reached >= 0 ? reached : (horizonNode >= 0 ? horizonNode : nearest); }
    };

    TimedGraphAStar(const ompl::base::SpaceInformationPtr &si, const world::DynamicEnvironment &environment,
                    const SearchSettings &settings, const StateTimeSpace::StateType &start, const Eigen::Vector2d &goal,
                    std::vector<Primitive> primitives, std::vector<Node> *nodes, const detail::SliceArchive *archive)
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

    ~TimedGraphAStar()
    {
        si_->freeState(from_);
        si_->freeState(to_);
    }

    /** Hands the slices the search built to archive (the next call's slices may be moved from them). */
    void archiveSlices(detail::SliceArchive *archive) { graph_.archiveInto(archive); }
    /** How many slices the search built, and how many of them it moved from another. */
    int builtSliceCount() const { return graph_.builtSliceCount(); }
    int movedSliceCount() const { return graph_.movedSliceCount(); }

    TimedGraphAStar(const TimedGraphAStar &) = delete;
    TimedGraphAStar &operator=(const TimedGraphAStar &) = delete;

    Outcome run(const ompl::base::PlannerTerminationCondition &ptc)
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
                direct.cost = node.g + stepCost(settings_.costMode, (direct.point - node.position).norm(),
                                                direct.arrival - node.time,
                                                clearance(node.position, node.time, direct.point, direct.arrival),
                                                maxRadius_, settings_.timeWeight);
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

private:
    /** A face PlaceNode places a node in: the node's own face or one across an edge, with the gate crossed. */
    struct Target
    {
        int face;
        double width;
        double radius;
        bool filled;
    };
    /** The node's own face first, then up to three neighbours. */
    struct Targets
    {
        std::array<Target, 4> faces;
        int count{0};
    };

    static std::uint64_t key(int slice, int face)
    {
        return (static_cast<std::uint64_t>(slice) << 32) | static_cast<std::uint32_t>(face);
    }

    StateTimeSpace::StateType *fromState() { return from_->as<StateTimeSpace::StateType>(); }
    StateTimeSpace::StateType *toState() { return to_->as<StateTimeSpace::StateType>(); }
    double heuristicAt(const Eigen::Vector2d &p) const
    {
        return settings_.heuristicWeight *
               heuristic(settings_.costMode, goal_, p, settings_.vMax, settings_.timeWeight);
    }
    /** The least clearance of the straight motion (p0, t0) -> (p1, t1) to the moving discs and static polygons, m. */
    double clearance(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1, double t1) const
    {
        return std::min(environment_.obstacles().minimumClearance(p0, t0, p1, t1),
                        environment_.staticObstacles().minimumClearance(p0, p1));
    }

    double radiusOf(int label) const
    {
        return label >= 0 ? environment_.obstacles().tracks()[static_cast<std::size_t>(label)].radius() : 0.0;
    }

    /** GoalReached: a straight motion from the node (held in from_) to the goal at full admissible speed, checked
        exactly; when that is blocked and a goal-reach radius is set, the same to the nearest point of that disc
        around the goal. *arrival is when it arrives, s, and *point where. */
    bool goalReached(const Node &node, double *arrival, Eigen::Vector2d *point)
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

    /** Whether the straight motion from the node (held in from_) to target at full admissible speed passes the
        exact validator; *arrival is when it arrives, s. */
    bool reaches(const Node &node, const Eigen::Vector2d &target, double *arrival)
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

    /** Expands node n: PlaceNode for its own face and each face across an edge. */
    void expand(int n, const Node &node)
    {
        const detail::TriangleSlice &slice = graph_.slice(node.slice);
        ++expansions_;
        Targets targets = placementTargets(node, slice);
        placeNodes(n, node, slice, &targets);
    }

    /** The faces to place nodes in, each with the width of the gate to it and its ends' larger safe distance. */
    Targets placementTargets(const Node &node, const detail::TriangleSlice &slice) const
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

    /** Where a primitive's motion from a node ends: position (m), time (s) and slice. */
    struct Landing
    {
        Eigen::Vector2d position;
        double time;
        int slice;
    };

    /** A primitive whose motion from the node being expanded ends inside some target face (moved to its end
        slice): its negated score, its index and the targets that contain its end (bit i for target i). */
    struct Candidate
    {
        double negativeScore;
        int primitive;
        unsigned targets;
    };

    /** PlaceNode for every target at once: each primitive, best first, fills the first unfilled target face its
        motion ends in (moved to its end slice), if the motion stays within the horizon and the workspace and
        passes the motion validator. The score is the paper's cos(v', p_rg) + |v'| tau, or the distance to the
        goal the motion gains, m (ties: the shorter motion first). Only primitives that end in a target are
        ranked. */
    void placeNodes(int n, const Node &node, const detail::TriangleSlice &slice, Targets *targets)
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
            if (addChild(n, node, primitive, landing, targets->faces[static_cast<std::size_t>(target)]) &&
                unfilled == 0)
                break;
        }
    }

    /** An axis-aligned box, m. */
    struct Box
    {
        Eigen::Vector2d lower{Eigen::Vector2d::Constant(INF)};
        Eigen::Vector2d upper{Eigen::Vector2d::Constant(-INF)};
        bool contains(const Eigen::Vector2d &p) const
        {
            return (p.array() >= lower.array()).all() && (p.array() <= upper.array()).all();
        }
    };

    /** The expansion's target faces moved to one slice, and a box around them a little larger than their borders'
        tolerance (a landing point outside it is in none of them). */
    struct MovedTargets
    {
        long expansion{-1};
        std::array<detail::TimedTriangleGraph::MovedFace, 4> faces;
        Box box;
    };

    /** The targets moved to slice k, computed once per expansion (placeNodes asks for the same few slices about
        forty times each). */
    const MovedTargets &movedTargets(const detail::TriangleSlice &slice, const Targets &targets, int k)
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

    /** Adds the node that primitive places from node n at landing, through target's gate, unless its (slice, face)
        key holds a node with a g as low. Nodes are never moved once created, so that their children's motions stay
        valid: a better placement for a key is a new node, and the key forgets the old one. */
    bool addChild(int n, const Node &node, const Primitive &primitive, const Landing &landing, const Target &target)
    {
        const double step = primitive.velocity.norm() * primitive.duration;
        const bool byClearance = settings_.costMode == CostMode::NAVI_CLEARANCE;
        const double g =
            node.g +
            stepCost(settings_.costMode, step, primitive.duration,
                     byClearance ? clearance(node.position, node.time, landing.position, landing.time) : target.width,
                     byClearance ? maxRadius_ : target.radius, settings_.timeWeight);
        const auto k = static_cast<std::size_t>(landing.slice);
        if (!located_[k] && unlocated_[k] < 0)
        {
            // The first node in a slice that is not located yet: nothing to compare it with, so its face (and the
            // slice itself) can wait until it is expanded or another node lands in the slice. Most slices that
            // nodes land in are never expanded.
            unlocated_[k] = pushNode({landing.position, primitive.velocity, landing.time, landing.slice,
                                      Node::UNLOCATED, g, g + heuristicAt(landing.position), n, false});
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

    /** Adds the node to the nodes and OPEN; returns its index. */
    int pushNode(const Node &node)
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

    /** The face of slice k that p lies in. The walk starts at the face found last in that slice: successive
        landings are close to each other. */
    int locate(int k, const Eigen::Vector2d &p)
    {
        int &hint = locateHints_[static_cast<std::size_t>(k)];
        hint = graph_.slice(k).locate(p, hint);
        return hint;
    }

    /** Builds slice k and locates the node that waits there unlocated, if any, keying it by its face. */
    void locateSlice(int k)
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

    const ompl::base::SpaceInformationPtr si_;
    const world::DynamicEnvironment &environment_;
    const SearchSettings settings_;
    const double t0_;
    const Eigen::Vector2d goal_;
    const std::vector<Primitive> primitives_;
    std::vector<Node> &nodes_;
    detail::TimedTriangleGraph graph_;
    /** A node's exact direct motion to the goal, waiting in OPEN (as -1 - its index) at the path's full cost. */
    struct GoalCandidate
    {
        int node;
        double arrival;
        Eigen::Vector2d point;
        double cost;
    };
    /** Ends the search with candidate's path: its node, then its direct motion to the goal. */
    static void reachVia(const GoalCandidate &candidate, Outcome *outcome)
    {
        outcome->reached = candidate.node;
        outcome->goalArrival = candidate.arrival;
        outcome->goalPoint = candidate.point;
    }
    std::vector<GoalCandidate> candidates_;
    /** The largest safe distance of the obstacles, m: the clearance cost's d0 is twice it. */
    double maxRadius_{0.0};
    using Entry = std::pair<double, int>;  // (f, node), or (g, -1 - candidate)
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open_;
    std::unordered_map<std::uint64_t, int> index_;
    ompl::base::State *from_;
    ompl::base::State *to_;
    /** Per slice, the current expansion's targets moved there. */
    std::vector<MovedTargets> movedTargets_;
    /** Per slice, the face the last landing in it was located in (-1: none yet). */
    std::vector<int> locateHints_;
    /** Per slice: whether its nodes are located (keyed by face), and else the one node waiting there (-1: none). */
    std::vector<char> located_;
    std::vector<int> unlocated_;
    long expansions_{0};
    /** The ranked primitives of one expansion. */
    std::vector<Candidate> ranked_;
    int nearest_{0};
    double nearestDistance_{0.0};
};

/** Back-tracks from node last to the start; the start keeps the robot's own state (startState), and a reached node
    gets the direct motion to the goal, arriving at goalArrival (s). */
std::shared_ptr<ompl::geometric::PathGeometric> backtrack(const ompl::base::SpaceInformationPtr &si,
                                                          const std::vector<Node> &nodes, int last, int reached,
                                                          double goalArrival, const ompl::base::State *startState,
                                                          const Eigen::Vector2d &goalPoint)
{
    std::vector<int> chain;
    for (int n = last; n >= 0; n = nodes[static_cast<std::size_t>(n)].parent)
        chain.push_back(n);
    std::reverse(chain.begin(), chain.end());
    auto path = std::make_shared<ompl::geometric::PathGeometric>(si);
    ompl::base::State *state = si->allocState();
    for (const int n : chain)
    {
        const auto &node = nodes[static_cast<std::size_t>(n)];
        if (n == 0)
            si->copyState(state, startState);
        else
            state->as<StateTimeSpace::StateType>()->set(node.position, node.velocity, node.time);
        path->append(state);
    }
    if (reached >= 0 && goalArrival > nodes[static_cast<std::size_t>(reached)].time)
    {
        const auto &node = nodes[static_cast<std::size_t>(reached)];
        const Eigen::Vector2d velocity = (goalPoint - node.position) / (goalArrival - node.time);
        state->as<StateTimeSpace::StateType>()->set(goalPoint, velocity, goalArrival);
        path->append(state);
    }
    si->freeState(state);
    return path;
}
}  // namespace

/** The state of one planning call, kept for getPlannerData: the nodes and how the search ended. */
struct StateTimeAStar::Search
{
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

StateTimeAStar::StateTimeAStar(const ompl::base::SpaceInformationPtr &si)
    : ompl::base::Planner(si, "ST-FE"), sliceArchive_(std::make_unique<detail::SliceArchive>())
{
    if (!dynamic_cast<const StateTimeSpace *>(si->getStateSpace().get()))
        throw world::Exception("ST-FE: the state space must be a stplan::spaces::StateTimeSpace");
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
                              "navi_gate,navi_distance,navi_clearance,time");
    declareParam<bool>("allow_wait", this, &StateTimeAStar::setAllowWait, &StateTimeAStar::getAllowWait, "0,1");
    declareParam<std::string>("placement_score", this, &StateTimeAStar::setPlacementScore,
                              &StateTimeAStar::getPlacementScore, "paper,progress");
    declareParam<double>("time_weight", this, &StateTimeAStar::setTimeWeight, &StateTimeAStar::getTimeWeight,
                         "0.:0.1:10.");
    declareParam<int>("speeds", this, &StateTimeAStar::setSpeeds, &StateTimeAStar::getSpeeds, "1:1:10");
    declareParam<std::string>("goal_reach", this, &StateTimeAStar::setGoalReach, &StateTimeAStar::getGoalReach,
                              "point,disc");
    declareParam<double>("heuristic_weight", this, &StateTimeAStar::setHeuristicWeight,
                         &StateTimeAStar::getHeuristicWeight, "1.:0.1:5.");
    declareParam<bool>("reuse_slices", this, &StateTimeAStar::setReuseSlices, &StateTimeAStar::getReuseSlices, "0,1");
}

StateTimeAStar::~StateTimeAStar() = default;

void StateTimeAStar::setReuseSlices(bool reuse)
{
    reuseSlices_ = reuse;
    if (!reuse)
        *sliceArchive_ = detail::SliceArchive();
}

void StateTimeAStar::setTimeStep(double timeStep)
{
    if (!(timeStep >= 0.01 && timeStep <= 1.0))
        throw world::Exception("ST-FE: time_step must be in [0.01, 1] s");
    timeStep_ = timeStep;
}

void StateTimeAStar::setHorizon(double horizon)
{
    if (!(horizon > 0.0 && std::isfinite(horizon)))
        throw world::Exception("ST-FE: horizon must be positive");
    horizon_ = horizon;
}

void StateTimeAStar::setHeadings(int headings)
{
    if (headings < 4 || headings > 360)
        throw world::Exception("ST-FE: headings must be in [4, 360]");
    headings_ = headings;
}

void StateTimeAStar::setDurations(int durations)
{
    if (durations < 1 || durations > 100)
        throw world::Exception("ST-FE: durations must be in [1, 100]");
    durations_ = durations;
}

void StateTimeAStar::setMaxDuration(double maxDuration)
{
    if (!(maxDuration > 0.0 && std::isfinite(maxDuration)))
        throw world::Exception("ST-FE: max_duration must be positive");
    maxDuration_ = maxDuration;
}

void StateTimeAStar::setCostMode(const std::string &mode)
{
    costMode_ = parseChoice("cost_mode", mode, COST_MODES);
}

std::string StateTimeAStar::getCostMode() const
{
    return choiceName(costMode_, COST_MODES);
}

void StateTimeAStar::setAllowWait(bool allow)
{
    allowWait_ = allow;
}

void StateTimeAStar::setPlacementScore(const std::string &score)
{
    placementScore_ = parseChoice("placement_score", score, PLACEMENT_SCORES);
}

std::string StateTimeAStar::getPlacementScore() const
{
    return choiceName(placementScore_, PLACEMENT_SCORES);
}

void StateTimeAStar::setTimeWeight(double weight)
{
    if (!(weight >= 0.0 && weight <= 100.0))
        throw world::Exception("ST-FE: time_weight must be in [0, 100] m/s");
    timeWeight_ = weight;
}

void StateTimeAStar::setHeuristicWeight(double weight)
{
    if (!(weight >= 1.0 && weight <= 5.0))
        throw world::Exception("ST-FE: heuristic_weight must be in [1, 5]");
    heuristicWeight_ = weight;
}

void StateTimeAStar::setSpeeds(int speeds)
{
    if (speeds < 1 || speeds > 10)
        throw world::Exception("ST-FE: speeds must be in [1, 10]");
    speeds_ = speeds;
}

void StateTimeAStar::setGoalReach(const std::string &reach)
{
    goalReachDisc_ = parseChoice("goal_reach", reach, GOAL_REACHES);
}

std::string StateTimeAStar::getGoalReach() const
{
    return choiceName(goalReachDisc_, GOAL_REACHES);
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
    PlanningQuery::requireChecker(*this);
}

ompl::base::PlannerStatus StateTimeAStar::solve(const ompl::base::PlannerTerminationCondition &ptc)
{
    // Every call is a fresh search from the first valid start, so the input states are read again.
    const PlanningQuery query =
        PlanningQuery::read(*this, pis_, {ompl::base::PlannerStatus::ABORT, /*fromFirstStart=*/true});
    if (query.status != ompl::base::PlannerStatus::UNKNOWN)
        return query.status;

    const double vMax = si_->getStateSpace()->as<StateTimeSpace>()->getVMax();
    const Eigen::Vector2d goal = query.goal->getGoalPosition();
    const auto *start = query.start->as<StateTimeSpace::StateType>();
    const int sliceCount = static_cast<int>(std::ceil(horizon_ / timeStep_ - 1e-9)) + 1;
    search_ = std::make_unique<Search>();
    search_->si = si_;
    search_->goal = goal;

    // The progress rule of the motion primitives is along the query's start-goal line.
    TimedGraphAStar astar(
        si_, *query.checker->getEnvironment(),
        {vMax, timeStep_, sliceCount, costMode_, placementScore_, timeWeight_,
         goalReachDisc_ ? GOAL_REACH_FRACTION * query.goal->getThreshold() : 0.0, heuristicWeight_},
        *start, goal,
        motionPrimitives(headings_, speeds_, durations_, maxDuration_, allowWait_, vMax, goal - start->position()),
        &search_->nodes, reuseSlices_ ? sliceArchive_.get() : nullptr);
    const TimedGraphAStar::Outcome outcome = astar.run(ptc);
    builtSlices_ = astar.builtSliceCount();
    movedSlices_ = astar.movedSliceCount();
    if (reuseSlices_)
        astar.archiveSlices(sliceArchive_.get());
    search_->goalArrival = outcome.goalArrival;
    search_->goalNode = outcome.reached;
    const int last = outcome.last();
    const auto path =
        backtrack(si_, search_->nodes, last, outcome.reached, outcome.goalArrival, query.start, outcome.goalPoint);

    if (outcome.reached >= 0)
    {
        pdef_->addSolutionPath(path, false, 0.0, getName());
        return ompl::base::PlannerStatus::EXACT_SOLUTION;
    }
    const double difference = (goal - search_->nodes[static_cast<std::size_t>(last)].position).norm();
    pdef_->addSolutionPath(path, true, difference, getName());
    OMPL_DEBUG("%s: partial solution (%s) %.3f m from the goal, %zu nodes", getName().c_str(),
               outcome.timedOut ? "time out" : (outcome.horizonNode >= 0 ? "horizon" : "open list exhausted"),
               difference, search_->nodes.size());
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
    detail::addSearchTree(data, states, search_->goalNode, [&](std::size_t i) { return nodes[i].parent; });
}
}  // namespace stplan::planners
