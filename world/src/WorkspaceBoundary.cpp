#include "stplan/world/WorkspaceBoundary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "stplan/world/Exception.h"

namespace stplan::world
{
namespace
{
constexpr double SLACK = 1e-9;
}

WorkspaceBoundary WorkspaceBoundary::rectangle(const Eigen::Vector2d &lower, const Eigen::Vector2d &upper)
{
    if (!lower.allFinite() || !upper.allFinite() || !(upper.x() > lower.x()) || !(upper.y() > lower.y()))
        throw Exception("WorkspaceBoundary: a rectangle needs finite corners with upper > lower on both axes");
    WorkspaceBoundary boundary;
    boundary.shape_ = Shape::RECTANGLE;
    boundary.lower_ = lower;
    boundary.upper_ = upper;
    boundary.center_ = 0.5 * (lower + upper);
    boundary.radius_ = 0.5 * std::min(upper.x() - lower.x(), upper.y() - lower.y());
    return boundary;
}

WorkspaceBoundary WorkspaceBoundary::circle(const Eigen::Vector2d &center, double radius)
{
    if (!center.allFinite() || !std::isfinite(radius) || radius <= 0.0)
        throw Exception("WorkspaceBoundary: a circle needs a finite centre and a positive radius");
    WorkspaceBoundary boundary;
    boundary.shape_ = Shape::CIRCLE;
    boundary.center_ = center;
    boundary.radius_ = radius;
    boundary.lower_ = center - Eigen::Vector2d::Constant(radius);
    boundary.upper_ = center + Eigen::Vector2d::Constant(radius);
    return boundary;
}

Eigen::Vector2d WorkspaceBoundary::lowerCorner() const
{
    return lower_;
}

Eigen::Vector2d WorkspaceBoundary::upperCorner() const
{
    return upper_;
}

double WorkspaceBoundary::radius() const
{
    return radius_;
}

bool WorkspaceBoundary::contains(const Eigen::Vector2d &p) const
{
    return signedDistance(p) >= -SLACK;
}

double WorkspaceBoundary::signedDistance(const Eigen::Vector2d &p) const
{
    if (shape_ == Shape::CIRCLE)
        return radius_ - (p - center_).norm();
    const Eigen::Vector2d below = lower_ - p;  // positive where p is below the lower corner
    const Eigen::Vector2d above = p - upper_;
    const Eigen::Vector2d outside = below.cwiseMax(above);  // per axis: > 0 outside, -distance to nearest side inside
    if (outside.maxCoeff() <= 0.0)
        return -outside.maxCoeff();
    return -outside.cwiseMax(0.0).norm();
}

Eigen::Vector2d WorkspaceBoundary::signedDistanceGradient(const Eigen::Vector2d &p) const
{
    if (shape_ == Shape::CIRCLE)
    {
        const Eigen::Vector2d d = p - center_;
        const double n = d.norm();
        return n > 0.0 ? Eigen::Vector2d(-d / n) : Eigen::Vector2d::Zero();
    }
    const Eigen::Vector2d below = lower_ - p;
    const Eigen::Vector2d above = p - upper_;
    Eigen::Vector2d outside = below.cwiseMax(above);
    Eigen::Vector2d sign(above.x() > below.x() ? 1.0 : -1.0, above.y() > below.y() ? 1.0 : -1.0);
    if (outside.maxCoeff() <= 0.0)
    {
        // Inside: the gradient points away from the nearest side.
        const int axis = outside.x() >= outside.y() ? 0 : 1;
        Eigen::Vector2d g = Eigen::Vector2d::Zero();
        g[axis] = -sign[axis];
        return g;
    }
    outside = outside.cwiseMax(0.0);
    const double n = outside.norm();
    return -(outside.cwiseProduct(sign)) / n;
}

double WorkspaceBoundary::insideFraction(const Eigen::Vector2d &p0, const Eigen::Vector2d &p1) const
{
    if (contains(p1))
        return 1.0;  // convex: both ends inside means the whole segment is
    const Eigen::Vector2d d = p1 - p0;
    if (shape_ == Shape::CIRCLE)
    {
        // Largest s with |p0 - c + s d| = R.
        const Eigen::Vector2d q = p0 - center_;
        const double a = d.squaredNorm();
        const double b = q.dot(d);
        const double c = q.squaredNorm() - radius_ * radius_;
        const double disc = std::max(0.0, b * b - a * c);
        return a > 0.0 ? std::clamp((-b + std::sqrt(disc)) / a, 0.0, 1.0) : 1.0;
    }
    double s = 1.0;
    for (int i = 0; i < 2; ++i)
    {
        if (d[i] > 0.0)
            s = std::min(s, (upper_[i] - p0[i]) / d[i]);
        else if (d[i] < 0.0)
            s = std::min(s, (lower_[i] - p0[i]) / d[i]);
    }
    return std::clamp(s, 0.0, 1.0);
}

std::string WorkspaceBoundary::describe() const
{
    char buffer[160];
    if (shape_ == Shape::CIRCLE)
        std::snprintf(buffer, sizeof(buffer), "circle centre (%.3f, %.3f) radius %.3f", center_.x(), center_.y(),
                      radius_);
    else
        std::snprintf(buffer, sizeof(buffer), "rectangle [%.3f, %.3f] - [%.3f, %.3f]", lower_.x(), lower_.y(),
                      upper_.x(), upper_.y());
    return buffer;
}
}  // namespace stplan::world
