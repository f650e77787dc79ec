#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "stplan/world/MovingObstacles.h"

namespace stplan::world
{
/** \brief A broad phase for motion checks against a set of moving discs: a space-time grid of the constant-velocity
    tracks (one sample and a tail, the shape of every prediction).

    From the earliest sample time on, time is cut into BUCKETS buckets of BUCKET_SECONDS; in each bucket the box each
    disc sweeps, padded by its radius, is entered in the cells of a uniform grid that it meets. A straight robot
    motion within those buckets needs the exact test only against the discs entered in the cells its own box meets,
    and against the tracks of other shapes; every other disc is farther than its radius throughout. So
    isMotionClear gives exactly MovingObstacles::isMotionClear's answer, from the same exact test of each disc, and
    outside the buckets (or with non-finite input) it is that function. DynamicEnvironment builds one whenever its
    obstacles change.

    The grid holds one entry per (bucket, cell, disc) met, about tracks x BUCKETS x cells per disc: with thousands of
    large discs close together that would be billions. Past maxEntries (MAX_ENTRIES, 5e7 entries or 200 MB, by
    default) no track is entered, and every query is the plain scan, with the same answers. */
class MovingObstacleGrid
{
public:
    static constexpr double BUCKET_SECONDS = 0.5;
    static constexpr int BUCKETS = 12;
    /** The most entries a grid holds; beyond, it indexes nothing. */
    static constexpr std::size_t MAX_ENTRIES = 50000000;

    MovingObstacleGrid() = default;
    /** \brief The grid of obstacles' constant-velocity tracks, or of none when it would hold more than maxEntries
        entries (counted before any is allocated). */
    explicit MovingObstacleGrid(const MovingObstacles &obstacles, std::size_t maxEntries = MAX_ENTRIES);

    /** \brief obstacles.isMotionClear(p0, t0, p1, t1, hint) for the obstacles the grid was built from: the same
        answer, and on a collision *hint names an obstacle the motion enters. */
    bool isMotionClear(const MovingObstacles &obstacles, const Eigen::Vector2d &p0, double t0,
                       const Eigen::Vector2d &p1, double t1, std::size_t *hint) const;

    /** \brief Whether any track is in the grid (else every query is a plain scan). */
    bool indexed() const { return !entries_.empty(); }

private:
    /** The cell range [first, last] of an interval along one axis, clamped to the grid. */
    void cellRange(double lower, double upper, double origin, int count, int *first, int *last) const;

    /** When bucket 0 begins, s. */
    double origin_{0.0};
    /** The grid: its lower corner, cell side (m) and size in cells. */
    Eigen::Vector2d lower_{0.0, 0.0};
    double cell_{1.0};
    double inverseCell_{1.0};
    int columns_{0};
    int rows_{0};
    /** Per (bucket, row, column), the range of entries_ holding the discs entered there (compressed rows). */
    std::vector<std::uint32_t> cellBegin_;
    std::vector<std::uint32_t> entries_;
    /** The tracks that are not in the grid (not of constant velocity), always checked. */
    std::vector<std::uint32_t> unindexed_;
};
}  // namespace stplan::world
