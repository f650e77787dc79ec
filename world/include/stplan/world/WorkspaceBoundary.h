#pragma once

#include <Eigen/Core>
#include <string>

namespace stplan::world
{
/** \brief The workspace: an axis-aligned rectangle (the simulation) or a circle (the ETH/UCY sequences). Both are
    convex, so a straight motion stays inside iff its two end points do. Points on the border are inside. */
class WorkspaceBoundary
{
public:
    enum class Shape
    {
        RECTANGLE,
        CIRCLE
    };

    /** \brief The rectangle [lower, upper]; throws stplan::world::Exception unless upper > lower on both axes. */
    static WorkspaceBoundary rectangle(const Eigen::Vector2d &lower, const Eigen::Vector2d &upper);
    /** \brief The disc of this centre and radius (m, positive). */
    static WorkspaceBoundary circle(const Eigen::Vector2d &center, double radius);

    Shape shape() const { return shape_; }
    /** \brief Lower corner of the bounding box. */
    Eigen::Vector2d lowerCorner() const;
    /** \brief Upper corner of the bounding box. */
    Eigen::Vector2d upperCorner() const;
    /** \brief The circle's centre, or the rectangle's. */
    const Eigen::Vector2d &center() const { return center_; }
    /** \brief The circle's radius (for a rectangle: half its smaller side). */
    double radius() const;

    /** \brief True when p is inside or on the border (with 1e-9 m of slack for rounding). */
    bool contains(const Eigen::Vector2d &p) const;
    /** \brief Distance from p to the border, positive inside, negative outside. */
    double signedDistance(const Eigen::Vector2d &p) const;
    /** \brief Gradient of signedDistance at p (unit length where defined). */
    Eigen::Vector2d signedDistanceGradient(const Eigen::Vector2d &p) const;
    /** \brief For p0 inside: the largest s in [0, 1] with p0 + s' (p1 - p0) inside for every s' in [0, s]. */
    double insideFraction(const Eigen::Vector2d &p0, const Eigen::Vector2d &p1) const;

    /** \brief "rectangle [x0, y0] - [x1, y1]" or "circle centre (x, y) radius r", for logs and errors. */
    std::string describe() const;

private:
    WorkspaceBoundary() = default;
    Shape shape_{Shape::RECTANGLE};
    Eigen::Vector2d lower_{0.0, 0.0};
    Eigen::Vector2d upper_{0.0, 0.0};
    Eigen::Vector2d center_{0.0, 0.0};
    double radius_{0.0};
};
}  // namespace stplan::world
