#pragma once

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "stplan/optimization/TimedEsdf.h"
#include "stplan/world/LinearMotion.h"
#include "stplan/world/MovingObstacles.h"
#include "stplan/world/StaticObstacles.h"

namespace stplan::optimization
{
/** \brief The exact Timed-ESDF over moving discs (the predicted obstacles) and static polygons: every query is a
    closed form over the obstacles, nothing is gridded. The default field of the back end.

    - distance(p, t) = min over discs present at t of |p - o_k(t)| - C_k, and over polygons of their signed
      distance minus their margin; the gradient is that of the minimising term.
    - sweptDistance(p, v, t, d): for a disc, either the distance between the robot's segment {p + v s : s in [0, d]}
      and the disc centre's segment {o_k(t + s) : s in [0, d]} as two sets of points (SEGMENT, the paper's extended
      velocity obstacle: the robot's segment must not overlap the obstacle's, which is stricter than needed and
      therefore safe), or the minimum over s of |p + v s - o_k(t + s)|, the time-synchronised distance that the
      motion validator checks (SYNCHRONIZED). In both cases minus C_k. For a polygon, the distance between the
      robot's segment and the polygon minus its margin (negative, from the segment's deepest sampled point, when
      it enters). The gradients follow from the closest points (envelope theorem): d/dp = n and d/dv = s* n, with n
      the unit vector between the closest points and s* the robot's time at its closest point.

    Obstacles are read through ObstacleTrack::forEachMotion, so tracks with turns, jumps and limited lives (the
    oracle's ground truth) are handled exactly, not only constant-velocity predictions. Queries at the times
    registered with setSlices() read a cache of the obstacles' states there; other times are computed directly. */
class AnalyticTimedEsdf : public TimedEsdf
{
public:
    /** \brief Which swept distance to use against moving discs. */
    enum class SweptQuery
    {
        /** Segment against segment, as sets of points (the paper's reading; conservative). */
        SEGMENT,
        /** Closest approach at equal times (what the motion validator tests; exact, less conservative). */
        SYNCHRONIZED
    };

    /** \brief Construction options. */
    struct Options
    {
        /** The swept query against moving discs. SEGMENT pushes the robot further from an obstacle's path (safer,
            longer detours); SYNCHRONIZED lets it pass behind an obstacle that has already gone by. */
        SweptQuery sweptQuery{SweptQuery::SEGMENT};
    };

    /** \brief A field over copies of the obstacles. */
    AnalyticTimedEsdf(world::MovingObstacles obstacles, world::StaticObstacles staticObstacles, const Options &options);
    AnalyticTimedEsdf(world::MovingObstacles obstacles, world::StaticObstacles staticObstacles)
        : AnalyticTimedEsdf(std::move(obstacles), std::move(staticObstacles), Options())
    {
    }

    /** \brief Caches the obstacles' positions at each times[k] and their motion over [times[k], times[k] +
        durations[k]] (times in s, increasing; durations in s, >= 0), so that the optimizer's queries at its support
        times loop over a flat array. Queries elsewhere stay exact. */
    void setSlices(const std::vector<double> &times, const std::vector<double> &durations);

    double distance(const Eigen::Vector2d &p, double t, Eigen::Vector2d *gradient) const override;
    double sweptDistance(const Eigen::Vector2d &p, const Eigen::Vector2d &v, double t, double duration,
                         Eigen::Vector2d *gradientPosition, Eigen::Vector2d *gradientVelocity) const override;
    /** Prunes every obstacle whose bounding circle stays bound away: an exact closest-point test only for the few
        within reach of the back end's hinge. At a cached time only the grid cells within reach are read, in the
        obstacles' order, so the result is the one of reading them all. */
    double distanceBelow(const Eigen::Vector2d &p, double t, double bound, Eigen::Vector2d *gradient) const override;
    double sweptDistanceBelow(const Eigen::Vector2d &p, const Eigen::Vector2d &v, double t, double duration,
                              double bound, Eigen::Vector2d *gradientPosition,
                              Eigen::Vector2d *gradientVelocity) const override;

    const world::MovingObstacles &obstacles() const { return obstacles_; }
    const world::StaticObstacles &staticObstacles() const { return staticObstacles_; }
    const Options &options() const { return options_; }

private:
    /** A disc's centre and safe distance at one time. */
    struct Disc
    {
        Eigen::Vector2d position;
        double radius;
    };
    /** A piece of a disc's linear motion and its safe distance, with the segment its centre sweeps. */
    struct Piece
    {
        Piece(const world::LinearMotion &m, double r)
            : motion(m),
              radius(r),
              end(m.at(m.timeEnd)),
              middle(0.5 * (m.position + end)),
              half(0.5 * (end - m.position).norm())
        {
        }
        world::LinearMotion motion;
        double radius;
        /** The centre at the piece's end, and the middle and half-length of the swept segment, m. */
        Eigen::Vector2d end;
        Eigen::Vector2d middle;
        double half;
    };
    /** A uniform grid of square cells over points: for each cell, the indices of the points in it, increasing. A
        small set (or a query without a finite radius) is read whole. */
    struct CellIndex
    {
        std::size_t count{0};
        Eigen::Vector2d origin{0.0, 0.0};
        double cell{1.0};
        int columns{0};
        int rows{0};
        /** Cell c holds items[start[c]] .. items[start[c + 1] - 1]; cells run row by row. */
        std::vector<int> start;
        std::vector<int> items;

        void build(const std::vector<Eigen::Vector2d> &points, double cellSize);
        /** Calls visit(i), in increasing order of i, for every point i within distance radius of center (and for
            some a little farther, or all of them). */
        template <class Visit>
        void forEachWithin(const Eigen::Vector2d &center, double radius, Visit &&visit) const;

    private:
        /** Appends to *out, in increasing order, the indices the grid holds in the cells within radius. */
        void gather(const Eigen::Vector2d &center, double radius, std::vector<int> *out) const;
    };
    /** The obstacles at one cached time and over its interval, each indexed by a grid (discs by their centre,
        pieces by the middle of their segment), with the largest radius and the largest half-length + radius. */
    struct Slice
    {
        double time;
        double duration;
        std::vector<Disc> discs;
        std::vector<Piece> pieces;
        CellIndex discCells;
        CellIndex pieceCells;
        double largestRadius{0.0};
        double largestPieceReach{0.0};
    };

    /** The cached slice at time t with at least this duration, or null. */
    const Slice *findSlice(double t, double duration) const;
    void collectDiscs(double t, std::vector<Disc> *discs) const;
    void collectPieces(double t, double duration, std::vector<Piece> *pieces) const;
    /** The swept distance to the static polygons, or bound (with zero gradients) if none is closer. */
    double staticSwept(const Eigen::Vector2d &p, const Eigen::Vector2d &v, double duration, double bound,
                       Eigen::Vector2d *gp, Eigen::Vector2d *gv) const;

    world::MovingObstacles obstacles_;
    world::StaticObstacles staticObstacles_;
    Options options_;
    std::vector<Slice> slices_;
};

template <class Visit>
void AnalyticTimedEsdf::CellIndex::forEachWithin(const Eigen::Vector2d &center, double radius, Visit &&visit) const
{
    if (columns == 0 || !std::isfinite(radius))
    {
        for (std::size_t i = 0; i < count; ++i)
            visit(i);
        return;
    }
    thread_local std::vector<int> candidates;
    candidates.clear();
    gather(center, radius, &candidates);
    for (const int i : candidates)
        visit(static_cast<std::size_t>(i));
}
}  // namespace stplan::optimization
