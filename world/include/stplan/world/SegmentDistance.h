#pragma once

#include <Eigen/Core>

namespace stplan::world
{
/** \brief Closed-form distance between two line segments in the plane, with the closest points: the geometry behind
    the static-polygon checks (StaticPolygon) and the swept query of the Timed-ESDF (stplan::optimization). */
namespace segment_distance
{
/** \brief The closest pair of points of the segments a0 + s (a1 - a0) and b0 + u (b1 - b0), s, u in [0, 1]. */
struct ClosestPoints
{
    /** Parameter of the closest point on the first segment, in [0, 1]. */
    double s{0.0};
    /** Parameter of the closest point on the second segment, in [0, 1]. */
    double u{0.0};
    /** The distance between the two points, m; 0 when the segments intersect. */
    double distance{0.0};
};

/** \brief The closest points of the segments [a0, a1] and [b0, b1] (either may be a single point). When the segments
    intersect (an orientation test) the distance is exactly 0 and (s, u) is an intersection; otherwise, in the
    plane, the minimum is attained at an end point of one of the segments, so it is the least of four point-segment
    distances. For parallel overlapping segments one of the closest pairs is returned. */
ClosestPoints closestPoints(const Eigen::Vector2d &a0, const Eigen::Vector2d &a1, const Eigen::Vector2d &b0,
                            const Eigen::Vector2d &b1);

/** \brief The parameter s in [0, 1] of the point of [a0, a1] closest to q, and the distance. */
ClosestPoints closestPointToPoint(const Eigen::Vector2d &a0, const Eigen::Vector2d &a1, const Eigen::Vector2d &q);

/** \brief True when the closed segments [a0, a1] and [b0, b1] share a point; if so and they are not parallel,
 *s and *u receive the parameters of the intersection. */
bool intersect(const Eigen::Vector2d &a0, const Eigen::Vector2d &a1, const Eigen::Vector2d &b0,
               const Eigen::Vector2d &b1, double *s, double *u);
}  // namespace segment_distance
}  // namespace stplan::world
