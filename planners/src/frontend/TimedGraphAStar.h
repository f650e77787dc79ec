#pragma once

#include <ompl/base/Planner.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>
#include <utility>
#include <vector>

#include "frontend/SliceArchive.h"
#include "frontend/TimedTriangleGraph.h"
#include "stplan/planners/frontend/StateTimeAStar.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/DynamicEnvironment.h"

namespace stplan::planners::detail
{
/** One planning call's A* over the timed triangle graph (Alg. 1), from the start node (slice 0) until GoalReached,
    the horizon, OPEN running out or the termination condition. Nodes are (slice, face) pairs, at most one per key. */
class TimedGraphAStar
{
public:
    using CostMode = StateTimeAStar::CostMode;
    using PlacementScore = StateTimeAStar::PlacementScore;
    using StateTimeSpace = spaces::StateTimeSpace;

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
                    std::vector<Primitive> primitives, std::vector<Node> *nodes, const detail::SliceArchive *archive);

    ~TimedGraphAStar();

    /** Hands the slices the search built to archive (the next call's slices may be moved from them). */
    void archiveSlices(detail::SliceArchive *archive) { graph_.archiveInto(archive); }
    /** How many slices the search built, and how many of them it moved from another. */
    int builtSliceCount() const { return graph_.builtSliceCount(); }
    int movedSliceCount() const { return graph_.movedSliceCount(); }

    TimedGraphAStar(const TimedGraphAStar &) = delete;
    TimedGraphAStar &operator=(const TimedGraphAStar &) = delete;

    Outcome run(const ompl::base::PlannerTerminationCondition &ptc);

private:
    static constexpr double INF = std::numeric_limits<double>::infinity();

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

    static std::uint64_t key(int slice, int face);

    StateTimeSpace::StateType *fromState() { return from_->as<StateTimeSpace::StateType>(); }
    StateTimeSpace::StateType *toState() { return to_->as<StateTimeSpace::StateType>(); }
    double heuristicAt(const Eigen::Vector2d &p) const;
    /** The least clearance of the straight motion (p0, t0) -> (p1, t1) to the moving discs and static polygons, m. */
    double clearance(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1, double t1) const;

    double radiusOf(int label) const;

    /** GoalReached: a straight motion from the node (held in from_) to the goal at full admissible speed, checked
        exactly; when that is blocked and a goal-reach radius is set, the same to the nearest point of that disc
        around the goal. *arrival is when it arrives, s, and *point where. */
    bool goalReached(const Node &node, double *arrival, Eigen::Vector2d *point);

    /** Whether the straight motion from the node (held in from_) to target at full admissible speed passes the
        exact validator; *arrival is when it arrives, s. */
    bool reaches(const Node &node, const Eigen::Vector2d &target, double *arrival);

    /** Expands node n: PlaceNode for its own face and each face across an edge. */
    void expand(int n, const Node &node);

    /** The faces to place nodes in, each with the width of the gate to it and its ends' larger safe distance. */
    Targets placementTargets(const Node &node, const detail::TriangleSlice &slice) const;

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
    void placeNodes(int n, const Node &node, const detail::TriangleSlice &slice, Targets *targets);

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
    const MovedTargets &movedTargets(const detail::TriangleSlice &slice, const Targets &targets, int k);

    /** Adds the node that primitive places from node n at landing, through target's gate, unless its (slice, face)
        key holds a node with a g as low. Nodes are never moved once created, so that their children's motions stay
        valid: a better placement for a key is a new node, and the key forgets the old one. */
    bool addChild(int n, const Node &node, const Primitive &primitive, const Landing &landing, const Target &target);

    /** Adds the node to the nodes and OPEN; returns its index. */
    int pushNode(const Node &node);

    /** The face of slice k that p lies in. The walk starts at the face found last in that slice: successive
        landings are close to each other. */
    int locate(int k, const Eigen::Vector2d &p);

    /** Builds slice k and locates the node that waits there unlocated, if any, keying it by its face. */
    void locateSlice(int k);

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
    static void reachVia(const GoalCandidate &candidate, Outcome *outcome);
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
}  // namespace stplan::planners::detail
