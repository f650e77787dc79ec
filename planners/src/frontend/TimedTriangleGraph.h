#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "frontend/SliceArchive.h"
#include "frontend/TriangleSlice.h"
#include "stplan/world/MovingObstacles.h"
#include "stplan/world/WorkspaceBoundary.h"

namespace stplan::planners::detail
{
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
