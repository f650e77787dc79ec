#include "stplan/world/StaticPolygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stplan/world/Exception.h"
#include "stplan/world/RelativeMotion.h"
#include "stplan/world/SegmentDistance.h"

namespace stplan::world
{
namespace
{
double cross(const Eigen::Vector2d &a, const Eigen::Vector2d &b)
{
    return a.x() * b.y() - a.y() * b.x();
}

/** The first s in [0, 1] at which p0 + s d enters the open rectangle {a + x e + y n : 0 < x < length, |y| < half}
    (e the unit edge direction, n its normal), or +inf. Liang-Barsky clipping against four half-planes. */
double firstEntryIntoSlab(const Eigen::Vector2d &p0, const Eigen::Vector2d &d, const Eigen::Vector2d &a,
                          const Eigen::Vector2d &e, double length, double half)
{
    const Eigen::Vector2d n(-e.y(), e.x());
    const Eigen::Vector2d r = p0 - a;
    const double x0 = r.dot(e);
    const double dx = d.dot(e);
    const double y0 = r.dot(n);
    const double dy = d.dot(n);
    // Each constraint reads alpha + beta s > 0.
    const double alpha[4] = {x0, length - x0, y0 + half, half - y0};
    const double beta[4] = {dx, -dx, dy, -dy};
    double low = 0.0;
    double high = 1.0;
    for (int k = 0; k < 4; ++k)
    {
        if (beta[k] == 0.0)
        {
            if (alpha[k] <= 0.0)
                return std::numeric_limits<double>::infinity();
            continue;
        }
        const double root = -alpha[k] / beta[k];
        if (beta[k] > 0.0)
            low = std::max(low, root);
        else
            high = std::min(high, root);
    }
    return low < high ? low : std::numeric_limits<double>::infinity();
}
}  // namespace

StaticPolygon::StaticPolygon(std::vector<Eigen::Vector2d> vertices, double margin)
    : vertices_(std::move(vertices)), margin_(margin)
{
    if (vertices_.size() < 3)
        throw Exception("StaticPolygon: a polygon needs at least three vertices");
    if (!std::isfinite(margin_) || margin_ < 0.0)
        throw Exception("StaticPolygon: the margin must be a finite number >= 0");
    double area2 = 0.0;
    const std::size_t n = vertices_.size();
    for (std::size_t i = 0; i < n; ++i)
    {
        if (!vertices_[i].allFinite())
            throw Exception("StaticPolygon: a vertex is not finite");
        if (vertices_[i] == vertices_[(i + 1) % n])
            throw Exception("StaticPolygon: two consecutive vertices coincide");
        area2 += cross(vertices_[i], vertices_[(i + 1) % n]);
    }
    if (!(std::abs(area2) > 0.0))
        throw Exception("StaticPolygon: the polygon has no area");
    // Simple: no two edges meet except adjacent ones at their shared vertex.
    for (std::size_t i = 0; i < n; ++i)
    {
        for (std::size_t j = i + 1; j < n; ++j)
        {
            const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
            const Eigen::Vector2d &a0 = vertices_[i];
            const Eigen::Vector2d &a1 = vertices_[(i + 1) % n];
            const Eigen::Vector2d &b0 = vertices_[j];
            const Eigen::Vector2d &b1 = vertices_[(j + 1) % n];
            if (!adjacent)
            {
                if (segment_distance::intersect(a0, a1, b0, b1, nullptr, nullptr))
                    throw Exception("StaticPolygon: the polygon intersects itself (edges " + std::to_string(i + 1) +
                                    " and " + std::to_string(j + 1) + ")");
            }
            else
            {
                // Adjacent edges may only share their common vertex: folding back onto each other is not simple.
                const Eigen::Vector2d &shared = j == i + 1 ? a1 : a0;
                const Eigen::Vector2d &otherA = j == i + 1 ? a0 : a1;
                const Eigen::Vector2d &otherB = j == i + 1 ? b1 : b0;
                if (cross(otherA - shared, otherB - shared) == 0.0 && (otherA - shared).dot(otherB - shared) > 0.0)
                    throw Exception("StaticPolygon: two adjacent edges overlap");
            }
        }
    }
    if (area2 < 0.0)
        std::reverse(vertices_.begin(), vertices_.end());
    lower_ = vertices_.front();
    upper_ = vertices_.front();
    for (const auto &v : vertices_)
    {
        lower_ = lower_.cwiseMin(v);
        upper_ = upper_.cwiseMax(v);
    }
}

bool StaticPolygon::contains(const Eigen::Vector2d &p) const
{
    // Even-odd rule with the half-open crossing convention; the border itself is reported as outside.
    const std::size_t n = vertices_.size();
    bool inside = false;
    for (std::size_t i = 0, j = n - 1; i < n; j = i++)
    {
        const Eigen::Vector2d &a = vertices_[i];
        const Eigen::Vector2d &b = vertices_[j];
        if (segment_distance::closestPointToPoint(a, b, p).distance == 0.0)
            return false;
        if ((a.y() > p.y()) != (b.y() > p.y()))
        {
            const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
            if (p.x() < x)
                inside = !inside;
        }
    }
    return inside;
}

double StaticPolygon::signedDistance(const Eigen::Vector2d &p, Eigen::Vector2d *gradient) const
{
    const std::size_t n = vertices_.size();
    double best = std::numeric_limits<double>::infinity();
    std::size_t bestEdge = 0;
    double bestS = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
        const auto c = segment_distance::closestPointToPoint(vertices_[i], vertices_[(i + 1) % n], p);
        if (c.distance < best)
        {
            best = c.distance;
            bestEdge = i;
            bestS = c.s;
        }
    }
    const bool inside = best > 0.0 && contains(p);
    if (gradient != nullptr)
    {
        const Eigen::Vector2d &a = vertices_[bestEdge];
        const Eigen::Vector2d &b = vertices_[(bestEdge + 1) % n];
        const Eigen::Vector2d closest = a + bestS * (b - a);
        if (best > 0.0)
            *gradient = (inside ? -1.0 : 1.0) * (p - closest) / best;
        else
        {
            // On the border: the outward normal of the edge (counter-clockwise vertices: the right-hand normal).
            const Eigen::Vector2d e = (b - a).normalized();
            *gradient = Eigen::Vector2d(e.y(), -e.x());
        }
    }
    return inside ? -best : best;
}

double StaticPolygon::clearance(const Eigen::Vector2d &p, Eigen::Vector2d *gradient) const
{
    return signedDistance(p, gradient) - margin_;
}

std::vector<double> StaticPolygon::borderEvents(const Eigen::Vector2d &p0, const Eigen::Vector2d &p1) const
{
    std::vector<double> events{0.0, 1.0};
    const std::size_t n = vertices_.size();
    for (std::size_t i = 0; i < n; ++i)
    {
        double s = 0.0;
        double u = 0.0;
        if (segment_distance::intersect(p0, p1, vertices_[i], vertices_[(i + 1) % n], &s, &u))
            events.push_back(s);
        // Vertices on the segment bound collinear overlaps with an edge.
        const auto onSegment = segment_distance::closestPointToPoint(p0, p1, vertices_[i]);
        if (onSegment.distance == 0.0)
            events.push_back(onSegment.s);
    }
    std::sort(events.begin(), events.end());
    events.erase(std::unique(events.begin(), events.end()), events.end());
    return events;
}

double StaticPolygon::minimumClearance(const Eigen::Vector2d &p0, const Eigen::Vector2d &p1) const
{
    const std::size_t n = vertices_.size();
    double distance = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i)
        distance =
            std::min(distance, segment_distance::closestPoints(p0, p1, vertices_[i], vertices_[(i + 1) % n]).distance);
    if (distance > 0.0)
    {
        // The segment does not meet the border: it is entirely outside or entirely inside.
        if (!contains(p0))
            return distance - margin_;
        return std::min(signedDistance(p0), signedDistance(p1)) - margin_;
    }
    // The segment touches or crosses the border: between consecutive border events it is entirely in or out.
    const std::vector<double> events = borderEvents(p0, p1);
    double least = 0.0;
    for (std::size_t k = 0; k + 1 < events.size(); ++k)
    {
        const Eigen::Vector2d middle = p0 + 0.5 * (events[k] + events[k + 1]) * (p1 - p0);
        if (contains(middle))
            least = std::min(least, signedDistance(middle));
    }
    return least - margin_;
}

double StaticPolygon::firstContactFraction(const Eigen::Vector2d &p0, const Eigen::Vector2d &p1) const
{
    const double infinity = std::numeric_limits<double>::infinity();
    if (clearance(p0) < 0.0)
        return 0.0;
    const Eigen::Vector2d d = p1 - p0;
    const std::size_t n = vertices_.size();
    double first = infinity;
    if (margin_ > 0.0)
    {
        // p0 is outside the inflated polygon, so the segment can only get in through some edge's capsule (the
        // interior is surrounded by them): the first entry into a union of open convex sets is the least entry.
        for (std::size_t i = 0; i < n; ++i)
        {
            const Eigen::Vector2d &a = vertices_[i];
            const Eigen::Vector2d &b = vertices_[(i + 1) % n];
            const double length = (b - a).norm();
            first = std::min(first, relative_motion::firstTimeWithin(p0 - a, d, 1.0, margin_));
            first = std::min(first, relative_motion::firstTimeWithin(p0 - b, d, 1.0, margin_));
            first = std::min(first, firstEntryIntoSlab(p0, d, a, (b - a) / length, length, margin_));
        }
        return first <= 1.0 ? first : infinity;
    }
    // Margin 0: the first border event after which the segment is inside.
    const std::vector<double> events = borderEvents(p0, p1);
    for (std::size_t k = 0; k + 1 < events.size(); ++k)
    {
        if (contains(p0 + 0.5 * (events[k] + events[k + 1]) * d))
            return events[k];
    }
    return infinity;
}
}  // namespace stplan::world
