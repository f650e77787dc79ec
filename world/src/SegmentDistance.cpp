#include "stplan/world/SegmentDistance.h"

#include <algorithm>
#include <cmath>

namespace stplan::world::segment_distance
{
namespace
{
double cross(const Eigen::Vector2d &a, const Eigen::Vector2d &b)
{
    return a.x() * b.y() - a.y() * b.x();
}

/** Sign of the orientation of (a, b, c): +1 counter-clockwise, -1 clockwise, 0 collinear. */
int orientation(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c)
{
    const double value = cross(b - a, c - a);
    return value > 0.0 ? 1 : (value < 0.0 ? -1 : 0);
}

/** For c collinear with [a, b]: is c within the segment's bounding box? */
bool onSegment(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c)
{
    return c.x() >= std::min(a.x(), b.x()) && c.x() <= std::max(a.x(), b.x()) && c.y() >= std::min(a.y(), b.y()) &&
           c.y() <= std::max(a.y(), b.y());
}
}  // namespace

ClosestPoints closestPointToPoint(const Eigen::Vector2d &a0, const Eigen::Vector2d &a1, const Eigen::Vector2d &q)
{
    const Eigen::Vector2d d = a1 - a0;
    const double length2 = d.squaredNorm();
    ClosestPoints result;
    result.s = length2 > 0.0 ? std::clamp((q - a0).dot(d) / length2, 0.0, 1.0) : 0.0;
    result.distance = (a0 + result.s * d - q).norm();
    return result;
}

bool intersect(const Eigen::Vector2d &a0, const Eigen::Vector2d &a1, const Eigen::Vector2d &b0,
               const Eigen::Vector2d &b1, double *s, double *u)
{
    const int o1 = orientation(a0, a1, b0);
    const int o2 = orientation(a0, a1, b1);
    const int o3 = orientation(b0, b1, a0);
    const int o4 = orientation(b0, b1, a1);
    bool hit = false;
    if (o1 != o2 && o3 != o4)
        hit = true;
    else if ((o1 == 0 && onSegment(a0, a1, b0)) || (o2 == 0 && onSegment(a0, a1, b1)) ||
             (o3 == 0 && onSegment(b0, b1, a0)) || (o4 == 0 && onSegment(b0, b1, a1)))
        hit = true;
    if (!hit)
        return false;
    const Eigen::Vector2d r = a1 - a0;
    const Eigen::Vector2d q = b1 - b0;
    const double denominator = cross(r, q);
    if (denominator != 0.0 && s != nullptr && u != nullptr)
    {
        *s = std::clamp(cross(b0 - a0, q) / denominator, 0.0, 1.0);
        *u = std::clamp(cross(b0 - a0, r) / denominator, 0.0, 1.0);
    }
    else if (s != nullptr && u != nullptr)
    {
        // Collinear and overlapping (or a degenerate segment): a shared end point is an intersection.
        if (o1 == 0 && onSegment(a0, a1, b0))
        {
            *u = 0.0;
            *s = closestPointToPoint(a0, a1, b0).s;
        }
        else if (o2 == 0 && onSegment(a0, a1, b1))
        {
            *u = 1.0;
            *s = closestPointToPoint(a0, a1, b1).s;
        }
        else if (o3 == 0 && onSegment(b0, b1, a0))
        {
            *s = 0.0;
            *u = closestPointToPoint(b0, b1, a0).s;
        }
        else
        {
            *s = 1.0;
            *u = closestPointToPoint(b0, b1, a1).s;
        }
    }
    return true;
}

ClosestPoints closestPoints(const Eigen::Vector2d &a0, const Eigen::Vector2d &a1, const Eigen::Vector2d &b0,
                            const Eigen::Vector2d &b1)
{
    ClosestPoints result;
    double s = 0.0;
    double u = 0.0;
    if (intersect(a0, a1, b0, b1, &s, &u))
    {
        result.s = s;
        result.u = u;
        result.distance = 0.0;
        return result;
    }
    // The segments do not meet, so the minimum lies at an end point of one of them (in the plane, the distance
    // between non-intersecting segments is attained at an end point of one segment).
    const ClosestPoints fromB0 = closestPointToPoint(a0, a1, b0);
    const ClosestPoints fromB1 = closestPointToPoint(a0, a1, b1);
    const ClosestPoints fromA0 = closestPointToPoint(b0, b1, a0);
    const ClosestPoints fromA1 = closestPointToPoint(b0, b1, a1);
    result = {fromB0.s, 0.0, fromB0.distance};
    if (fromB1.distance < result.distance)
        result = {fromB1.s, 1.0, fromB1.distance};
    if (fromA0.distance < result.distance)
        result = {0.0, fromA0.s, fromA0.distance};
    if (fromA1.distance < result.distance)
        result = {1.0, fromA1.s, fromA1.distance};
    return result;
}
}  // namespace stplan::world::segment_distance
