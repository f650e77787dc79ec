#include "stplan/planners/reference/SafeIntervals.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stplan::planners
{
std::vector<TimeInterval> safeIntervals(const world::MovingObstacles &obstacles, const Eigen::Vector2d &p,
                                        double timeBegin, double timeEnd)
{
    constexpr double INF = std::numeric_limits<double>::infinity();
    // The times at which some disc covers p, as intervals, from each linear piece: |d - v s|^2 < r^2 with
    // d = p - o(piece begin), s the time into the piece, is a quadratic in s.
    std::vector<TimeInterval> covered;
    for (const auto &track : obstacles.tracks())
    {
        const double r2 = track.radius() * track.radius();
        track.forEachMotion(timeBegin, timeEnd,
                            [&](const world::LinearMotion &piece)
                            {
                                const Eigen::Vector2d d = p - piece.position;
                                const double length = piece.timeEnd - piece.timeBegin;
                                const double a = piece.velocity.squaredNorm();
                                const double c = d.squaredNorm() - r2;
                                if (a <= 1e-24 || (std::isfinite(length) && a * length * length <= 1e-24))
                                {
                                    if (c < 0.0)
                                        covered.push_back({piece.timeBegin, piece.timeEnd});
                                    return;
                                }
                                const double halfB = -d.dot(piece.velocity);
                                const double discriminant = halfB * halfB - a * c;
                                if (discriminant <= 0.0)
                                    return;  // never closer than the radius (or only touching)
                                const double root = std::sqrt(discriminant);
                                const double lo = std::max((-halfB - root) / a, 0.0);
                                const double hi = std::min((-halfB + root) / a, length);
                                if (lo < hi || (lo == hi && c < 0.0))
                                    covered.push_back({piece.timeBegin + lo, piece.timeBegin + hi});
                            });
    }
    std::sort(covered.begin(), covered.end(),
              [](const TimeInterval &x, const TimeInterval &y) { return x.begin < y.begin; });

    // The gaps between the covered times are safe, closed at both ends (at a covered interval's ends the disc is
    // exactly its radius away, which is clear).
    std::vector<TimeInterval> safe;
    double freeFrom = timeBegin;
    for (const TimeInterval &c : covered)
    {
        if (c.begin > freeFrom)
            safe.push_back({freeFrom, c.begin});
        freeFrom = std::max(freeFrom, c.end);
    }
    if (freeFrom < timeEnd || covered.empty())
        safe.push_back({freeFrom, INF});
    return safe;
}
}  // namespace stplan::planners
