#pragma once

#include <Eigen/Core>
#include <vector>

namespace stplan::world
{
/** \brief A static obstacle of any simple (non-self-intersecting) polygonal shape, for walls, furniture and
    pillars in a scenario file.

    The robot is a point: it collides iff it comes closer than margin (m) to the polygon, or enters it. Points on
    the border of that region are clear, as for the moving discs, where touching at exactly C_s is not a collision.
    The vertices are stored counter-clockwise.

    Every query is closed form, nothing is sampled: the point queries use the nearest edge and the even-odd rule,
    the segment queries the exact segment-segment distance (stplan::world::segment_distance) and, for margin 0, the
    exact crossing parameters of the segment with the polygon's edges. */
class StaticPolygon
{
public:
    /** \brief Throws stplan::world::Exception unless there are at least three finite vertices, the polygon is simple
        (no two non-adjacent edges meet) and has a positive area, and margin is finite and not negative. */
    explicit StaticPolygon(std::vector<Eigen::Vector2d> vertices, double margin = 0.0);

    /** \brief The vertices, counter-clockwise, m. */
    const std::vector<Eigen::Vector2d> &vertices() const { return vertices_; }
    /** \brief The clearance the robot must keep from the polygon, m (0: it may touch the border). */
    double margin() const { return margin_; }
    /** \brief Lower corner of the polygon's bounding box (not inflated by the margin), m. */
    const Eigen::Vector2d &lowerCorner() const { return lower_; }
    /** \brief Upper corner of the polygon's bounding box (not inflated by the margin), m. */
    const Eigen::Vector2d &upperCorner() const { return upper_; }

    /** \brief True when p is strictly inside the polygon (the border is outside). */
    bool contains(const Eigen::Vector2d &p) const;

    /** \brief Distance from p to the polygon's border, m: positive outside, negative inside, 0 on the border. If
        gradient is given it receives the gradient with respect to p (unit length except on the border, where it is
        the outward direction of the nearest edge). */
    double signedDistance(const Eigen::Vector2d &p, Eigen::Vector2d *gradient = nullptr) const;

    /** \brief signedDistance(p) - margin(): negative iff p is in collision. */
    double clearance(const Eigen::Vector2d &p, Eigen::Vector2d *gradient = nullptr) const;

    /** \brief The minimum of clearance() over the straight segment [p0, p1]. Exact whenever the segment stays
        outside the polygon (the result is then the segment-to-polygon distance minus the margin). When the segment
        enters the polygon the result is negative and is the least clearance at the segment's end points and at the
        midpoints between its crossings with the border, so its sign is exact and its value an upper bound of the
        true minimum. */
    double minimumClearance(const Eigen::Vector2d &p0, const Eigen::Vector2d &p1) const;

    /** \brief The smallest s in [0, 1] such that p0 + s' (p1 - p0) is in collision for s' just above s (0 when p0
        itself is), or +inf when the segment is clear. Exact: for a positive margin the first entry into the union
        of the edges' capsules, for margin 0 the first crossing into the interior. */
    double firstContactFraction(const Eigen::Vector2d &p0, const Eigen::Vector2d &p1) const;

private:
    /** Parameters in [0, 1] at which the segment meets the border (crossings and the ends of collinear overlaps),
        plus 0 and 1, sorted. */
    std::vector<double> borderEvents(const Eigen::Vector2d &p0, const Eigen::Vector2d &p1) const;

    std::vector<Eigen::Vector2d> vertices_;
    double margin_;
    Eigen::Vector2d lower_;
    Eigen::Vector2d upper_;
};
}  // namespace stplan::world
