#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "stplan/world/MovingObstacles.h"
#include "stplan/world/StaticObstacles.h"
#include "stplan/world/WorkspaceBoundary.h"

namespace stplan::benchmarks
{
/** \brief A ground-truth check of one straight state-time segment, written apart from the exact motion validator
    (ompl_ext's StateTimeMotionValidator, RelativeMotion, SegmentDistance, ObstacleTrack::forEachMotion and
    StaticPolygon's queries): it reads only the raw data of the obstacles (each track's sample times and positions,
    tail velocity and radius; each polygon's vertices and margin; the boundary's corners, centre and radius) and
    evaluates the segment with its own code, twice, by two different methods:

    - exact: per linear piece of each obstacle's motion, the closed-form minimum of |d0 + dv s| over s in [0, T]
      (the unconstrained minimiser of the quadratic |d0 + dv s|^2, clamped to [0, T]), plus the distance at every
      sample time inside the segment to where the disc is then (after a jump, its new position), which covers a
      single-sample track and a jump at a track's end; for a polygon, the exact
      segment-edge distances and the segment's pieces between its crossings with the border (inside or not);
    - dense: the robot and every obstacle at times t0, t0 + step, ..., t1 (step 1 ms by default), positions
      interpolated exactly from the samples and the tail velocity; for a polygon, the signed distance of each
      sampled point.

    A segment is rejected for a reason when: TIME, t1 <= t0 (or not finite); SPEED, max(|dx|, |dy|) >
    vMax dt (1 + speedRelativeTolerance) + speedAbsoluteTolerance; WORKSPACE, an end point is outside the
    rectangle or circle by more than workspaceTolerance (both are convex, so the ends decide); DISC_EXACT /
    DISC_DENSE, the distance to an obstacle centre present at that time falls below the obstacle's radius by more
    than distanceTolerance (touching at exactly the radius is not a collision); POLYGON_EXACT / POLYGON_DENSE, the
    clearance to a static polygon (its margin included) falls below -distanceTolerance. */
class IndependentSegmentCheck
{
public:
    /** \brief The tolerances of the check. */
    struct Options
    {
        /** Sampling step of the dense test, s, positive. */
        double denseStep{1e-3};
        /** Relative slack on the per-axis speed limit (the exact validator allows the same 1e-9). */
        double speedRelativeTolerance{1e-9};
        /** Absolute slack on the displacement per axis, m (the exact validator allows the same 1e-12). */
        double speedAbsoluteTolerance{1e-12};
        /** How far a clearance may fall below zero before the segment counts as colliding, m. */
        double distanceTolerance{1e-9};
        /** How far an end point may lie outside the workspace, m (WorkspaceBoundary::contains allows 1e-9). */
        double workspaceTolerance{1e-9};
    };

    /** \brief One straight motion of the robot from (p0, t0) to (p1, t1). */
    struct Segment
    {
        Eigen::Vector2d p0{0.0, 0.0};
        double t0{0.0};
        Eigen::Vector2d p1{0.0, 0.0};
        double t1{0.0};
    };

    enum Reason
    {
        TIME,
        SPEED,
        WORKSPACE,
        DISC_EXACT,
        DISC_DENSE,
        POLYGON_EXACT,
        POLYGON_DENSE,
        REASON_COUNT
    };

    /** \brief The least clearance one method found: value in m (+inf when nothing is present), where (the obstacle's
        id or polygon index, -1 for none) and when (s). */
    struct Clearance
    {
        double value{std::numeric_limits<double>::infinity()};
        int where{-1};
        double time{std::numeric_limits<double>::quiet_NaN()};
    };

    /** \brief Everything the check measured on one segment. */
    struct Verdict
    {
        bool rejected[REASON_COUNT]{};
        /** max(|dx|, |dy|) / (vMax dt); NaN unless time moves forward. */
        double speedRatio{std::numeric_limits<double>::quiet_NaN()};
        /** How far the farther end point lies outside the workspace, m (negative inside). */
        double workspaceExcess{0.0};
        Clearance discExact;
        Clearance discDense;
        Clearance polygonExact;
        Clearance polygonDense;

        bool any() const
        {
            return std::any_of(std::begin(rejected), std::end(rejected), [](bool r) { return r; });
        }
    };

    /** \brief A disc obstacle as the check sees it: copies of an ObstacleTrack's samples, tail and radius. */
    struct Disc
    {
        int id{0};
        double radius{0.0};
        std::vector<double> times;
        std::vector<Eigen::Vector2d> positions;
        bool hasTail{false};
        Eigen::Vector2d tail{0.0, 0.0};
    };

    /** \brief A static polygon as the check sees it: its vertices (either orientation) and margin, m. */
    struct Polygon
    {
        std::vector<Eigen::Vector2d> vertices;
        double margin{0.0};
    };

    IndependentSegmentCheck(const world::WorkspaceBoundary &boundary, double vMax, const world::MovingObstacles &discs,
                            const world::StaticObstacles &polygons, const Options &options)
        : circle_(boundary.shape() == world::WorkspaceBoundary::Shape::CIRCLE),
          lower_(boundary.lowerCorner()),
          upper_(boundary.upperCorner()),
          center_(boundary.center()),
          radius_(circle_ ? boundary.radius() : 0.0),
          vMax_(vMax),
          options_(options)
    {
        for (const auto &track : discs.tracks())
            discs_.push_back(
                {track.id(), track.radius(), track.times(), track.positions(), track.hasTail(), track.tailVelocity()});
        for (const auto &polygon : polygons.polygons())
            polygons_.push_back({polygon.vertices(), polygon.margin()});
    }

    const std::vector<Disc> &discs() const { return discs_; }
    const std::vector<Polygon> &polygons() const { return polygons_; }
    const Options &options() const { return options_; }

    /** \brief Checks the segment by every rule; see the class documentation. */
    Verdict check(const Segment &segment) const
    {
        Verdict verdict;
        const double dt = segment.t1 - segment.t0;
        const bool forward = std::isfinite(dt) && dt > 0.0;
        verdict.rejected[TIME] = !forward;
        const Eigen::Vector2d displacement = segment.p1 - segment.p0;
        const double largest = std::max(std::abs(displacement.x()), std::abs(displacement.y()));
        if (forward)
        {
            verdict.speedRatio = largest / (vMax_ * dt);
            verdict.rejected[SPEED] =
                largest > vMax_ * dt * (1.0 + options_.speedRelativeTolerance) + options_.speedAbsoluteTolerance;
        }
        verdict.workspaceExcess = std::max(outsideBy(segment.p0), outsideBy(segment.p1));
        verdict.rejected[WORKSPACE] = !(verdict.workspaceExcess <= options_.workspaceTolerance);
        if (!forward)
            return verdict;  // the obstacle tests need a motion forward in time
        for (const Disc &disc : discs_)
        {
            keepLeast(&verdict.discExact, exactDiscClearance(segment, disc), disc.id);
            keepLeast(&verdict.discDense, denseDiscClearance(segment, disc, options_.denseStep), disc.id);
        }
        for (std::size_t k = 0; k < polygons_.size(); ++k)
        {
            keepLeast(&verdict.polygonExact, exactPolygonClearance(segment, polygons_[k]), static_cast<int>(k));
            keepLeast(&verdict.polygonDense, densePolygonClearance(segment, polygons_[k], options_.denseStep),
                      static_cast<int>(k));
        }
        const double limit = -options_.distanceTolerance;
        verdict.rejected[DISC_EXACT] = verdict.discExact.value < limit;
        verdict.rejected[DISC_DENSE] = verdict.discDense.value < limit;
        verdict.rejected[POLYGON_EXACT] = verdict.polygonExact.value < limit;
        verdict.rejected[POLYGON_DENSE] = verdict.polygonDense.value < limit;
        return verdict;
    }

    static const char *reasonName(Reason reason)
    {
        static const char *const NAMES[REASON_COUNT] = {"time",       "speed",         "workspace",    "disc_exact",
                                                        "disc_dense", "polygon_exact", "polygon_dense"};
        return NAMES[reason];
    }

    /** \brief Where the disc is at time t (after a jump at t, its new position); false when it is absent then. */
    static bool discPosition(const Disc &disc, double t, Eigen::Vector2d *position)
    {
        const std::size_t n = disc.times.size();
        if (n == 0 || t < disc.times.front() || (t > disc.times.back() && !disc.hasTail))
            return false;
        // The last sample at or before t (of several at the same time, the last one).
        std::size_t lo = 0;
        std::size_t hi = n;
        while (hi - lo > 1)
        {
            const std::size_t mid = lo + (hi - lo) / 2;
            if (disc.times[mid] <= t)
                lo = mid;
            else
                hi = mid;
        }
        if (lo + 1 == n)
            *position = disc.positions[lo] + disc.tail * (t - disc.times[lo]);
        else
        {
            const double fraction = (t - disc.times[lo]) / (disc.times[lo + 1] - disc.times[lo]);
            *position = disc.positions[lo] + (disc.positions[lo + 1] - disc.positions[lo]) * fraction;
        }
        return true;
    }

    /** \brief The minimum of |d0 + dv s| over s in [0, duration] (duration >= 0), and the minimising s. */
    static double minimumDistance(const Eigen::Vector2d &d0, const Eigen::Vector2d &dv, double duration,
                                  double *argument = nullptr)
    {
        const double a = dv.dot(dv);
        const double s = a > 0.0 ? std::clamp(-d0.dot(dv) / a, 0.0, duration) : 0.0;
        if (argument != nullptr)
            *argument = s;
        return (d0 + dv * s).norm();
    }

    /** \brief The exact least (distance - radius) between the segment and the disc, with its time. */
    static Clearance exactDiscClearance(const Segment &segment, const Disc &disc)
    {
        Clearance least;
        const Eigen::Vector2d robotVelocity = (segment.p1 - segment.p0) / (segment.t1 - segment.t0);
        const auto robotAt = [&](double t) -> Eigen::Vector2d { return segment.p0 + robotVelocity * (t - segment.t0); };
        // Piece k of the disc's motion runs from sample k at velocity v over [times[k], end].
        const auto visitPiece = [&](std::size_t k, const Eigen::Vector2d &velocity, double end)
        {
            const double a = std::max(segment.t0, disc.times[k]);
            const double b = std::min(segment.t1, end);
            if (a > b)
                return;
            const Eigen::Vector2d obstacle = disc.positions[k] + velocity * (a - disc.times[k]);
            double s = 0.0;
            const double distance = minimumDistance(robotAt(a) - obstacle, robotVelocity - velocity, b - a, &s);
            keepLeast(&least, Clearance{distance - disc.radius, disc.id, a + s}, disc.id);
        };
        const std::size_t n = disc.times.size();
        for (std::size_t k = 0; k + 1 < n; ++k)
        {
            const double duration = disc.times[k + 1] - disc.times[k];
            if (duration > 0.0)
                visitPiece(k, (disc.positions[k + 1] - disc.positions[k]) / duration, disc.times[k + 1]);
        }
        if (n > 0 && disc.hasTail)
            visitPiece(n - 1, disc.tail, std::numeric_limits<double>::infinity());
        // Every sample time inside the segment, where the disc is at its last sample of that time: a track of a
        // single instant, and the instant after a jump at the track's end.
        for (std::size_t k = 0; k < n; ++k)
            if (disc.times[k] >= segment.t0 && disc.times[k] <= segment.t1 &&
                (k + 1 == n || disc.times[k + 1] != disc.times[k]))
                keepLeast(&least,
                          Clearance{(robotAt(disc.times[k]) - disc.positions[k]).norm() - disc.radius, disc.id,
                                    disc.times[k]},
                          disc.id);
        return least;
    }

    /** \brief The least (distance - radius) over the times t0, t0 + step, ..., t1 at which the disc is present. */
    static Clearance denseDiscClearance(const Segment &segment, const Disc &disc, double step)
    {
        Clearance least;
        const double duration = segment.t1 - segment.t0;
        const auto steps = static_cast<long long>(std::ceil(duration / step));
        Eigen::Vector2d obstacle;
        for (long long i = 0; i <= steps; ++i)
        {
            const double t = i == steps ? segment.t1 : segment.t0 + static_cast<double>(i) * step;
            if (!discPosition(disc, t, &obstacle))
                continue;
            const Eigen::Vector2d robot = segment.p0 + (segment.p1 - segment.p0) * ((t - segment.t0) / duration);
            keepLeast(&least, Clearance{(robot - obstacle).norm() - disc.radius, disc.id, t}, disc.id);
        }
        return least;
    }

    /** \brief The distance between the segments [a0, a1] and [b0, b1], m (0 when they meet). */
    static double segmentDistance(const Eigen::Vector2d &a0, const Eigen::Vector2d &a1, const Eigen::Vector2d &b0,
                                  const Eigen::Vector2d &b1)
    {
        const auto side = [](const Eigen::Vector2d &p, const Eigen::Vector2d &q, const Eigen::Vector2d &r)
        { return cross(q - p, r - p); };
        const double s1 = side(a0, a1, b0);
        const double s2 = side(a0, a1, b1);
        const double s3 = side(b0, b1, a0);
        const double s4 = side(b0, b1, a1);
        if (((s1 > 0.0 && s2 < 0.0) || (s1 < 0.0 && s2 > 0.0)) && ((s3 > 0.0 && s4 < 0.0) || (s3 < 0.0 && s4 > 0.0)))
            return 0.0;  // a proper crossing; touching and collinear cases give 0 below
        return std::min({pointSegmentDistance(a0, b0, b1), pointSegmentDistance(a1, b0, b1),
                         pointSegmentDistance(b0, a0, a1), pointSegmentDistance(b1, a0, a1)});
    }

    /** \brief The distance from p to the segment [q0, q1], m. */
    static double pointSegmentDistance(const Eigen::Vector2d &p, const Eigen::Vector2d &q0, const Eigen::Vector2d &q1)
    {
        const Eigen::Vector2d edge = q1 - q0;
        const double length2 = edge.dot(edge);
        const double s = length2 > 0.0 ? std::clamp((p - q0).dot(edge) / length2, 0.0, 1.0) : 0.0;
        return (p - (q0 + edge * s)).norm();
    }

    /** \brief The polygon's signed distance at p, m: distance to its border, negative strictly inside (even-odd). */
    static double polygonSignedDistance(const Polygon &polygon, const Eigen::Vector2d &p)
    {
        const std::size_t n = polygon.vertices.size();
        double distance = std::numeric_limits<double>::infinity();
        bool inside = false;
        for (std::size_t i = 0, j = n - 1; i < n; j = i++)
        {
            const Eigen::Vector2d &a = polygon.vertices[i];
            const Eigen::Vector2d &b = polygon.vertices[j];
            distance = std::min(distance, pointSegmentDistance(p, a, b));
            if ((a.y() > p.y()) != (b.y() > p.y()) &&
                p.x() < a.x() + (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()))
                inside = !inside;
        }
        return inside && distance > 0.0 ? -distance : distance;
    }

    /** \brief The exact least clearance (signed distance - margin) of the segment's points to the polygon, m: the
        segment-edge distance when the segment stays outside; otherwise the least signed distance over the segment's
        end points and the midpoints between its crossings with the border (negative: its sign is exact). */
    static Clearance exactPolygonClearance(const Segment &segment, const Polygon &polygon)
    {
        const std::size_t n = polygon.vertices.size();
        const Eigen::Vector2d d = segment.p1 - segment.p0;
        std::vector<double> events{0.0, 1.0};
        double edgeDistance = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0, j = n - 1; i < n; j = i++)
        {
            const Eigen::Vector2d &q0 = polygon.vertices[j];
            const Eigen::Vector2d &q1 = polygon.vertices[i];
            edgeDistance = std::min(edgeDistance, segmentDistance(segment.p0, segment.p1, q0, q1));
            addCrossings(segment.p0, d, q0, q1 - q0, &events);
        }
        std::sort(events.begin(), events.end());
        double deepest = std::numeric_limits<double>::infinity();
        double deepestFraction = 0.0;
        const auto probe = [&](double s)
        {
            const double value = polygonSignedDistance(polygon, segment.p0 + d * s);
            if (value < deepest)
            {
                deepest = value;
                deepestFraction = s;
            }
        };
        probe(0.0);
        for (std::size_t k = 0; k + 1 < events.size(); ++k)
            probe(0.5 * (events[k] + events[k + 1]));
        probe(1.0);
        const double inside = deepest < 0.0 ? deepest : edgeDistance;
        return {inside - polygon.margin, -1, segment.t0 + (segment.t1 - segment.t0) * deepestFraction};
    }

    /** \brief The least clearance (signed distance - margin) over the dense sample points of the segment, m. */
    static Clearance densePolygonClearance(const Segment &segment, const Polygon &polygon, double step)
    {
        Clearance least;
        const double duration = segment.t1 - segment.t0;
        const auto steps = static_cast<long long>(std::ceil(duration / step));
        for (long long i = 0; i <= steps; ++i)
        {
            const double t = i == steps ? segment.t1 : segment.t0 + static_cast<double>(i) * step;
            const Eigen::Vector2d robot = segment.p0 + (segment.p1 - segment.p0) * ((t - segment.t0) / duration);
            keepLeast(&least, Clearance{polygonSignedDistance(polygon, robot) - polygon.margin, -1, t}, -1);
        }
        return least;
    }

private:
    static double cross(const Eigen::Vector2d &a, const Eigen::Vector2d &b) { return a.x() * b.y() - a.y() * b.x(); }

    static void keepLeast(Clearance *least, const Clearance &candidate, int where)
    {
        if (candidate.value < least->value)
            *least = {candidate.value, where, candidate.time};
    }

    /** Parameters s in [0, 1] where p + s d meets the edge q + u e, u in [0, 1] (both ends of a collinear overlap). */
    static void addCrossings(const Eigen::Vector2d &p, const Eigen::Vector2d &d, const Eigen::Vector2d &q,
                             const Eigen::Vector2d &e, std::vector<double> *events)
    {
        const double denominator = cross(d, e);
        const Eigen::Vector2d w = q - p;
        if (denominator != 0.0)
        {
            const double s = cross(w, e) / denominator;
            const double u = cross(w, d) / denominator;
            if (s >= 0.0 && s <= 1.0 && u >= 0.0 && u <= 1.0)
                events->push_back(s);
            return;
        }
        const double length2 = d.dot(d);
        if (cross(w, d) != 0.0 || length2 == 0.0)
            return;  // parallel apart, or a point segment
        events->push_back(std::clamp(w.dot(d) / length2, 0.0, 1.0));
        events->push_back(std::clamp((w + e).dot(d) / length2, 0.0, 1.0));
    }

    double outsideBy(const Eigen::Vector2d &p) const
    {
        if (circle_)
            return (p - center_).norm() - radius_;
        const Eigen::Vector2d below = lower_ - p;
        const Eigen::Vector2d above = p - upper_;
        return std::max({below.x(), below.y(), above.x(), above.y()});
    }

    bool circle_;
    Eigen::Vector2d lower_;
    Eigen::Vector2d upper_;
    Eigen::Vector2d center_;
    double radius_;
    double vMax_;
    Options options_;
    std::vector<Disc> discs_;
    std::vector<Polygon> polygons_;
};
}  // namespace stplan::benchmarks
