#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "stplan/world/ObstacleTrack.h"

namespace stplan::world
{
/** \brief A set of moving disc obstacles, each an ObstacleTrack. The same type holds the ground truth of a scenario
    and the constant-velocity prediction a planner receives. */
class MovingObstacles
{
public:
    MovingObstacles() = default;
    explicit MovingObstacles(std::vector<ObstacleTrack> tracks) : tracks_(std::move(tracks)) {}

    void add(ObstacleTrack track) { tracks_.push_back(std::move(track)); }
    const std::vector<ObstacleTrack> &tracks() const { return tracks_; }
    std::vector<ObstacleTrack> &tracks() { return tracks_; }
    std::size_t size() const { return tracks_.size(); }
    bool empty() const { return tracks_.empty(); }

    /** \brief Distance from p to the nearest obstacle centre present at time t, minus that obstacle's radius
        (negative inside a disc); +inf when none is present. */
    double clearance(const Eigen::Vector2d &p, double t) const;

    /** \brief True when every obstacle present at t is at least its radius away from p. */
    bool isClear(const Eigen::Vector2d &p, double t) const;

    /** \brief Minimum over the straight robot motion from (p0, t0) to (p1, t1) of the distance to each obstacle
        centre minus that obstacle's radius, exact for linear motion (closed form per linear piece); +inf when no
        obstacle is present during [t0, t1]. Requires t1 >= t0. */
    double minimumClearance(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1, double t1) const;

    /** \brief Whether minimumClearance(p0, t0, p1, t1) >= 0, decided the same way but stopping at the first
        obstacle that the motion enters (the motion validator's question). */
    bool isMotionClear(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1, double t1) const;
    /** \brief The same answer, looking first at obstacle *hint (an index into tracks(); any value is allowed), and
        on a collision writing into *hint the index of an obstacle the motion enters. Successive motions from one
        place tend to be blocked by the same obstacle: the motion validator keeps the last one as its hint. */
    bool isMotionClear(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1, double t1,
                       std::size_t *hint) const;
    /** \brief Whether the motion stays at least its radius away from obstacle i alone (an index into tracks()),
        decided as isMotionClear decides it for each obstacle. */
    bool isMotionClearOf(std::size_t i, const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1,
                         double t1) const;
    /** \brief The obstacles that come within their radius of the box [lower, upper] at some time in [t0, t1] (by
        the bounding box of each linear piece, so a few more than strictly do), in their order: what a query
        confined to the box over that time can meet. */
    MovingObstacles near(const Eigen::Vector2d &lower, const Eigen::Vector2d &upper, double t0, double t1) const;

    /** \brief The earliest time in [t0, t1] at which the straight robot motion from (p0, t0) to (p1, t1) is strictly
        inside some obstacle's disc, or +inf if it never is. Exact for linear motion. */
    double firstContactTime(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1, double t1) const;

private:
    std::vector<ObstacleTrack> tracks_;
};
}  // namespace stplan::world
