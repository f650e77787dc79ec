#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "CgalTypes.h"
#include "stplan/ompl_ext/MovingObstacles.h"
#include "stplan/ompl_ext/WorkspaceBoundary.h"

namespace stplan::planners::detail
{
/** \brief One time slice of the timed triangle graph: the Delaunay triangulation of the obstacles' predicted
    positions at one time plus fixed boundary vertices, whose convex hull contains the whole workspace, so that
    every admissible position lies in a face. Faces are numbered 0..faceCount()-1. */
class TriangleSlice
{
public:
    /** \brief Vertex labels: an obstacle index (>= 0) or a boundary vertex (< 0). */
    using Triple = std::array<int, 3>;

    TriangleSlice(const std::vector<Eigen::Vector2d> &obstaclePositions, const std::vector<int> &obstacleIndices,
                  const std::vector<Eigen::Vector2d> &boundaryVertices);

    int faceCount() const { return static_cast<int>(faces_.size()); }
    /** \brief The face containing p (a point on an edge or vertex gets one of its faces), or -1 outside the hull.
        hint is a face id to start the walk from, or -1. */
    int locate(const Eigen::Vector2d &p, int hint = -1) const;
    /** \brief The faces across each of the face's three edges (-1 where the edge is on the hull). neighbor(f)[i] is
        across the edge opposite vertex i. */
    const std::array<int, 3> &neighbors(int face) const { return neighbors_[face]; }
    /** \brief The labels of the face's three vertices. */
    const Triple &vertices(int face) const { return vertices_[face]; }
    /** \brief The length of the edge opposite vertex i of the face: the width of that gate, m. */
    double gateWidth(int face, int i) const { return gateWidths_[face][i]; }
    /** \brief The position of a vertex label in this slice. */
    const Eigen::Vector2d &vertexPosition(int face, int i) const { return vertexPositions_[face][i]; }

private:
    Delaunay triangulation_;
    std::vector<Delaunay::Face_handle> faces_;
    std::vector<std::array<int, 3>> neighbors_;
    std::vector<Triple> vertices_;
    std::vector<std::array<double, 3>> gateWidths_;
    std::vector<std::array<Eigen::Vector2d, 3>> vertexPositions_;
};

/** \brief The paper's timed triangle graph G: slices t_k = t0 + k dt, k = 0..K-1, of the predicted obstacles'
    Delaunay triangulation, built lazily and cached for one planning call. */
class TimedTriangleGraph
{
public:
    /** \brief Obstacles whose predicted position at a slice's time lies outside the hull of the boundary vertices
        are left out of that slice (they cannot split the workspace). */
    TimedTriangleGraph(const ext::MovingObstacles &prediction, const ext::WorkspaceBoundary &boundary, double t0,
                       double dt, int sliceCount);

    int sliceCount() const { return static_cast<int>(slices_.size()); }
    double sliceTime(int k) const { return t0_ + k * dt_; }
    /** \brief The slice index nearest time t, clamped to the graph. */
    int sliceAt(double t) const;
    /** \brief Slice k, built on first use. */
    const TriangleSlice &slice(int k);

    /** \brief True when p lies in the triangle spanned by the three labels' positions at slice k's time (its border
        included): the face "moved" to another time. Uses the cached positions of slice k. */
    bool containsAt(const TriangleSlice::Triple &labels, int k, const Eigen::Vector2d &p);

    /** \brief The fixed boundary vertices: the rectangle's corners, or a polygon circumscribing the circle. */
    const std::vector<Eigen::Vector2d> &boundaryVertices() const { return boundaryVertices_; }

private:
    const ext::MovingObstacles &prediction_;
    double t0_;
    double dt_;
    std::vector<Eigen::Vector2d> boundaryVertices_;
    Eigen::Vector2d hullLower_;
    Eigen::Vector2d hullUpper_;
    std::vector<std::unique_ptr<TriangleSlice>> slices_;
    /** Every obstacle's predicted position at each slice's time (NaN when absent), computed on first use. */
    std::vector<std::vector<Eigen::Vector2d>> positions_;

    const std::vector<Eigen::Vector2d> &positionsAt(int k);
};
}  // namespace stplan::planners::detail
