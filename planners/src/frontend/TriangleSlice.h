#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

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
    /** movedFrom's triangulation step: a copy of base with the `gone` vertices removed and the `kept` ones
        (vertex, place among the new obstacles) moved to their new positions; a kept vertex on a face the move
        would invert or flatten is marked in `reinserted` and removed instead (at base's position, where its last
        faces merged recorded in `removedAt`), and the move tried again. Null if a removal fails or it takes more
        than a few attempts. */
    static std::unique_ptr<TriangleSlice> movedVertices(const TriangleSlice &base,
                                                        const std::vector<Eigen::Vector2d> &obstaclePositions,
                                                        const std::vector<int> &obstacleIndices,
                                                        const std::vector<int> &gone,
                                                        const std::vector<std::pair<std::size_t, std::size_t>> &kept,
                                                        std::vector<char> *reinserted, std::vector<int> *removedAt);
    /** Marks in `reinserted` the obstacle vertices (those from boundaryCount on) of the faces that are not
        counterclockwise; whether there are any. */
    bool markInvertedFaces(std::size_t boundaryCount, std::vector<char> *reinserted) const;
    /** movedFrom's insertion step: the new obstacles at the places `added` (with no hint), then the re-inserted
        kept vertices (appended to `added`, each near where it was removed), and Lawson's flips; false if an
        insertion or the flips fail. */
    bool insertMoved(const std::vector<Eigen::Vector2d> &obstaclePositions, const std::vector<int> &obstacleIndices,
                     const std::vector<std::pair<std::size_t, std::size_t>> &kept, const std::vector<char> &reinserted,
                     const std::vector<int> &removedAt, std::vector<std::size_t> *added);
    /** movedFrom's numbering step: unless nothing was removed or inserted and every kept vertex is in its place,
        the vertices numbered boundary first, then by their place among the new obstacles (the base's first
        basePointCount vertices, then the inserted ones in the order of `added`). */
    void renumberMoved(std::size_t basePointCount, std::size_t boundaryCount, bool anyGone,
                       const std::vector<std::pair<std::size_t, std::size_t>> &kept,
                       const std::vector<char> &reinserted, const std::vector<std::size_t> &added);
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
}  // namespace stplan::planners::detail
