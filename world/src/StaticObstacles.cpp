#include "stplan/world/StaticObstacles.h"

#include <algorithm>
#include <limits>

namespace stplan::world
{
double StaticObstacles::clearance(const Eigen::Vector2d &p, Eigen::Vector2d *gradient) const
{
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector2d g;
    for (const auto &polygon : polygons_)
    {
        const double c = polygon.clearance(p, gradient != nullptr ? &g : nullptr);
        if (c < best)
        {
            best = c;
            if (gradient != nullptr)
                *gradient = g;
        }
    }
    if (gradient != nullptr && polygons_.empty())
        gradient->setZero();
    return best;
}

bool StaticObstacles::isClear(const Eigen::Vector2d &p) const
{
    return std::all_of(polygons_.begin(), polygons_.end(),
                       [&](const StaticPolygon &polygon) { return polygon.clearance(p) >= 0.0; });
}

double StaticObstacles::minimumClearance(const Eigen::Vector2d &p0, const Eigen::Vector2d &p1) const
{
    double best = std::numeric_limits<double>::infinity();
    for (const auto &polygon : polygons_)
        best = std::min(best, polygon.minimumClearance(p0, p1));
    return best;
}

double StaticObstacles::firstContactFraction(const Eigen::Vector2d &p0, const Eigen::Vector2d &p1) const
{
    double first = std::numeric_limits<double>::infinity();
    for (const auto &polygon : polygons_)
        first = std::min(first, polygon.firstContactFraction(p0, p1));
    return first;
}
}  // namespace stplan::world
