#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "stplan/world/MovingObstacles.h"
#include "stplan/world/WorkspaceBoundary.h"

namespace stplan::planners::detail
{
/** \brief One time slice of the timed triangle graph: the Delaunay triangulation of the obstacles' predicted
    positions at one time plus fixed boundary vertices, whose convex hull contains the whole workspace, so that
    every admissible position lies in a face. Faces are numbered 0..faceCount()-1; their corners run counterclockwise.

    A slice is built by CGAL's Delaunay_triangulation_2, or (moved()) from the slice of another time: its structure,
    with obstacles that left or entered the hull removed or inserted and every vertex at its new position, repaired
    by Lawson's edge flips. Both use CGAL's exact predicates, so either way the result is a Delaunay triangulation
    (the same one wherever no four vertices are cocircular). */
class TriangleSlice
{
public:
    /** \brief Vertex labels: an obstacle index (>= 0) or a boundary vertex (< 0). */
    using Triple = std::array<int, 3>;

    /** \brief Triangulates the boundary vertices (labels -1, -2, ...) and the obstacle positions (labelled by
        obstacleIndices); an obstacle at the position of an earlier vertex is left out. */
    TriangleSlice(const std::vector<Eigen::Vector2d> &obstaclePositions, const std::vector<int> &obstacleIndices,
                  const std::vector<Eigen::Vector2d> &boundaryVertices);

    /** \brief The slice of the given obstacles (obstaclePositions[i] for label obstacleIndices[i], the boundary
        vertices unchanged) made from base, a slice of the same boundary at another time: base's faces with the
        obstacles base has and these lack removed (by flips down to degree 3, at base's positions), the others
        moved to their new positions, the new ones inserted, and every edge repaired to Delaunay by Lawson's flips.
        Null when that cannot be done this way (base left an obstacle out, a face would be inverted or flat at the
        new positions, a new obstacle falls on an edge or vertex): triangulate anew then. */
    static std::unique_ptr<TriangleSlice> moved(const TriangleSlice &base,
                                                const std::vector<Eigen::Vector2d> &obstaclePositions,
                                                const std::vector<int> &obstacleIndices);
    /** \brief The same from a base whose labels name other obstacles: base label l is obstacle baseToNew[l] here
        (-1, or l beyond the table: gone). The slice of an earlier planning call, whose prediction listed the
        obstacles differently, serves as a base this way. */
    static std::unique_ptr<TriangleSlice> moved(const TriangleSlice &base,
                                                const std::vector<Eigen::Vector2d> &obstaclePositions,
                                                const std::vector<int> &obstacleIndices,
                                                const std::vector<int> &baseToNew);

    int faceCount() const { return static_cast<int>(corners_.size()); }
    /** \brief The face containing p (a point on an edge or vertex gets one of its faces), or -1 outside the hull.
        hint is a face id to start the walk from, or -1. */
    int locate(const Eigen::Vector2d &p, int hint = -1) const;
    /** \brief The faces across each of the face's three edges (-1 where the edge is on the hull). neighbor(f)[i] is
        across the edge opposite vertex i. */
    const std::array<int, 3> &neighbors(int face) const { return neighbors_[face]; }
    /** \brief The labels of the face's three vertices. */
    const Triple &vertices(int face) const { return vertices_[face]; }
    /** \brief The length of the edge opposite vertex i of the face: the width of that gate, m. */
    double gateWidth(int face, int i) const
    {
        return (vertexPosition(face, (i + 1) % 3) - vertexPosition(face, (i + 2) % 3)).norm();
    }
    /** \brief The position of the face's vertex i in this slice. */
    const Eigen::Vector2d &vertexPosition(int face, int i) const
    {
        return points_[static_cast<std::size_t>(corners_[static_cast<std::size_t>(face)][static_cast<std::size_t>(i)])];
    }
    /** \brief The labels of the obstacles this slice was built from, in the order given. */
    const std::vector<int> &obstacleIndices() const { return obstacleIndices_; }

private:
    TriangleSlice() = default;
    /** moved(), with the base's obstacles matched to the new ones through baseToNew when it is given. */
    static std::unique_ptr<TriangleSlice> movedFrom(const TriangleSlice &base,
                                                    const std::vector<Eigen::Vector2d> &obstaclePositions,
                                                    const std::vector<int> &obstacleIndices,
                                                    const std::vector<int> *baseToNew);
    /** Lawson's flips until every edge is locally Delaunay; false if that takes implausibly many flips. */
    bool restoreDelaunay();
    /** Whether vertex d lies strictly inside the circle through the counterclockwise vertices a, b, c, exactly. */
    bool inCircle(int a, int b, int c, int d) const;
    /** Flips the edge opposite corner i of the face: the two faces across it become the other diagonal's. */
    void flip(int face, int i);
    /** Flips the edge opposite corner i of the face if the quadrilateral of its two faces is strictly convex. */
    bool flipIfConvex(int face, int i);
    /** Removes vertex v, which must be interior: flips its edges until it has three, then merges its faces into
        one, whose id it returns (the other two are marked dead: corner 0 = -1); -1 when no edge can be flipped. */
    int removeVertex(int v);
    /** Adds a vertex at p strictly inside a face (found by a walk from hint, a face id or -1), splitting that face
        in three; false when p is outside the hull or on an edge or vertex. */
    bool insertVertex(int label, const Eigen::Vector2d &p, int hint);
    /** Drops dead faces and renumbers vertex v as vertexId[v] (-1: a removed vertex). */
    void compact(const std::vector<int> &vertexId);
    /** Fills the per-face labels from the corners. */
    void finish();
    /** CGAL's exact orientation of (vertex a, vertex b, p): +1 left turn, 0 collinear, -1 right turn. */
    int side(int a, int b, const Eigen::Vector2d &p) const;
    /** Whether the vertices a, b, c turn left (counterclockwise, not flat), exactly. */
    bool leftTurn(int a, int b, int c) const { return side(a, b, points_[static_cast<std::size_t>(c)]) > 0; }
    /** Which of face g's neighbours is face f. */
    int cornerFacing(int g, int f) const;
    /** In face's neighbours (none if face < 0), from becomes to. */
    void repoint(int face, int from, int to);

    std::vector<int> obstacleIndices_;
    /** Whether every obstacle given is a vertex (none coincided with an earlier vertex). */
    bool everyObstacleIsAVertex_{true};
    /** Per vertex: its label and position. Vertices 0..B-1 are the boundary's, then the obstacles' in order. */
    std::vector<int> labels_;
    std::vector<Eigen::Vector2d> points_;
    /** Per face: its vertices, counterclockwise, and the faces across the edges opposite them. */
    std::vector<std::array<int, 3>> corners_;
    std::vector<std::array<int, 3>> neighbors_;
    std::vector<Triple> vertices_;
    /** While moved() removes vertices: a face of each vertex. */
    std::vector<int> vertexFace_;
};

/** \brief The slices one TimedTriangleGraph built, kept after its planning call (TimedTriangleGraph::archiveInto)
    so that the next call's graph can move its slices from them (TimedTriangleGraph::useArchive): consecutive calls
    slice nearly the same times of nearly the same prediction. */
struct SliceArchive
{
    /** The boundary vertices of the graph: slices are reused only with the same ones. */
    std::vector<Eigen::Vector2d> boundaryVertices;
    /** The track id of each obstacle label of that call's prediction. */
    std::vector<int> ids;
    /** The built slices and their times, s. */
    std::vector<double> times;
    std::vector<std::unique_ptr<TriangleSlice>> slices;
};

/** \brief The paper's timed triangle graph G: slices t_k = t0 + k dt, k = 0..K-1, of the predicted obstacles'
    Delaunay triangulation, built lazily and cached for one planning call. */
class TimedTriangleGraph
{
public:
    /** \brief Obstacles whose predicted position at a slice's time lies outside the hull of the boundary vertices
        are left out of that slice (they cannot split the workspace). */
    TimedTriangleGraph(const world::MovingObstacles &prediction, const world::WorkspaceBoundary &boundary, double t0,
                       double dt, int sliceCount);

    int sliceCount() const { return static_cast<int>(slices_.size()); }
    double sliceTime(int k) const { return t0_ + k * dt_; }
    /** \brief The slice index nearest time t, clamped to the graph. */
    int sliceAt(double t) const
    {
        // std::lround clamped to the slices, without the library call (half away from zero; x - k is exact here).
        const double x = (t - t0_) / dt_;
        const int last = sliceCount() - 1;
        if (!(x > 0.0))
            return 0;
        if (x >= last)
            return last;
        int k = static_cast<int>(x);
        if (x - k >= 0.5)
            ++k;
        return k;
    }
    /** \brief Slice k, built on first use: moved (TriangleSlice::moved) from the nearest built slice (of this graph,
        or of the archive) when one is at most three slices away and the move works, else triangulated anew. */
    const TriangleSlice &slice(int k);

    /** \brief How many of the slices built so far were moved from another slice rather than triangulated anew. */
    int movedSliceCount() const { return movedSlices_; }
    /** \brief How many slices were built so far. */
    int builtSliceCount() const { return builtSlices_; }

    /** \brief Lets slices be moved from archive's slices too (when the boundary is the same; obstacles matched by
        track id, and with a repeated id not at all): slice() takes the nearest in time of this graph's and archive's.
        The result is the same Delaunay triangulation; archive must outlive the graph's use of it. */
    void useArchive(const SliceArchive *archive);
    /** \brief Hands the slices built so far to archive (replacing what it held), with their times, the track ids
        and the boundary. The graph has no slices afterwards. */
    void archiveInto(SliceArchive *archive);

    /** \brief A face "moved" to another slice's time: the triangle its three labels span there. */
    struct MovedFace
    {
        std::array<Eigen::Vector2d, 3> corner;
        /** The sign of its orientation, and the tolerance of the border test (a tiny negative area). */
        double sign{0.0};
        double tolerance{0.0};
        /** False when a label is absent at that time or the triangle has collapsed: it contains nothing. */
        bool valid{false};

        /** \brief True when p lies in the triangle, its border included. */
        bool contains(const Eigen::Vector2d &p) const
        {
            return valid && sign * cross(corner[0], corner[1], p) >= tolerance &&
                   sign * cross(corner[1], corner[2], p) >= tolerance &&
                   sign * cross(corner[2], corner[0], p) >= tolerance;
        }
        /** \brief Twice the signed area of the triangle (a, b, c). */
        static double cross(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c)
        {
            return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
        }
    };

    /** \brief The triangle the three labels span at slice k's time (cached positions of slice k). */
    MovedFace movedFace(const TriangleSlice::Triple &labels, int k);
    /** \brief True when p lies in the triangle spanned by the three labels' positions at slice k's time (its border
        included): movedFace(labels, k).contains(p). */
    bool containsAt(const TriangleSlice::Triple &labels, int k, const Eigen::Vector2d &p)
    {
        return movedFace(labels, k).contains(p);
    }

    /** \brief The fixed boundary vertices: the rectangle's corners, or a polygon circumscribing the circle. */
    const std::vector<Eigen::Vector2d> &boundaryVertices() const { return boundaryVertices_; }

private:
    const world::MovingObstacles &prediction_;
    double t0_;
    double dt_;
    std::vector<Eigen::Vector2d> boundaryVertices_;
    /** Positions closer than sqrt(surelyInsideSquared_) to hullCenter_ are strictly inside the hull. */
    Eigen::Vector2d hullCenter_;
    double surelyInsideSquared_{0.0};
    Eigen::Vector2d hullLower_;
    Eigen::Vector2d hullUpper_;
    std::vector<std::unique_ptr<TriangleSlice>> slices_;
    int movedSlices_{0};
    int builtSlices_{0};
    /** An earlier call's slices (useArchive), and its labels mapped to this prediction's (-1: gone). */
    const SliceArchive *archive_{nullptr};
    std::vector<int> archiveToNew_;
    /** Every obstacle's predicted position at each slice's time (NaN when absent), computed on first use. */
    std::vector<std::vector<Eigen::Vector2d>> positions_;

    const std::vector<Eigen::Vector2d> &positionsAt(int k);
};
}  // namespace stplan::planners::detail
