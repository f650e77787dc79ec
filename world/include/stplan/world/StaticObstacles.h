#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <utility>
#include <vector>

#include "stplan/world/StaticPolygon.h"

namespace stplan::world
{
/** \brief The static obstacles of a scenario: polygons that never move (StaticPolygon). The validity checker and
    the motion validator test them next to the moving discs, exactly, and the Timed-ESDF optimizer keeps its
    safety margin from them. An empty set (the default) changes nothing. */
class StaticObstacles
{
public:
    StaticObstacles() = default;
    explicit StaticObstacles(std::vector<StaticPolygon> polygons) : polygons_(std::move(polygons)) {}

    void add(StaticPolygon polygon) { polygons_.push_back(std::move(polygon)); }
    const std::vector<StaticPolygon> &polygons() const { return polygons_; }
    std::size_t size() const { return polygons_.size(); }
    bool empty() const { return polygons_.empty(); }

    /** \brief The least StaticPolygon::clearance() of p, m (negative in collision), +inf without polygons; the
        gradient (if given) is that of the nearest polygon. */
    double clearance(const Eigen::Vector2d &p, Eigen::Vector2d *gradient = nullptr) const;

    /** \brief True when p is clear of every polygon (clearance >= 0). */
    bool isClear(const Eigen::Vector2d &p) const;

    /** \brief The least StaticPolygon::minimumClearance() over the segment [p0, p1], m; +inf without polygons. Its
        sign is exact: the segment is clear iff the result is >= 0. */
    double minimumClearance(const Eigen::Vector2d &p0, const Eigen::Vector2d &p1) const;

    /** \brief The least StaticPolygon::firstContactFraction() of the segment [p0, p1]: the fraction at which it
        first collides, or +inf when it never does. */
    double firstContactFraction(const Eigen::Vector2d &p0, const Eigen::Vector2d &p1) const;

private:
    std::vector<StaticPolygon> polygons_;
};
}  // namespace stplan::world
