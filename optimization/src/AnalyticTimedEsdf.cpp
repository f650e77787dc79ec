#include "stplan/optimization/AnalyticTimedEsdf.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stplan/ompl_ext/RelativeMotion.h"
#include "stplan/ompl_ext/SegmentDistance.h"
#include "stplan/spaces/Exception.h"

namespace stplan::optimization
{
namespace
{
constexpr double INF = std::numeric_limits<double>::infinity();
/** Samples of the robot segment (plus its start) used when it enters a static polygon. */
constexpr int POLYGON_SAMPLES = 8;

/** Unit vector along d, or an arbitrary fixed unit vector when d is zero (a collision at a single point has no
    preferred escape direction; any fixed choice keeps the residual and its Jacobian consistent). */
Eigen::Vector2d unitOr(const Eigen::Vector2d &d, double norm)
{
    return norm > 0.0 ? Eigen::Vector2d(d / norm) : Eigen::Vector2d(1.0, 0.0);
}

/** Keeps the smallest candidate value and its gradients. */
struct Minimum
{
    double value{INF};
    Eigen::Vector2d gradientPosition{Eigen::Vector2d::Zero()};
    Eigen::Vector2d gradientVelocity{Eigen::Vector2d::Zero()};

    void offer(double candidate, const Eigen::Vector2d &gp, const Eigen::Vector2d &gv)
    {
        if (candidate < value)
        {
            value = candidate;
            gradientPosition = gp;
            gradientVelocity = gv;
        }
    }
};
}  // namespace

AnalyticTimedEsdf::AnalyticTimedEsdf(ext::MovingObstacles obstacles, ext::StaticObstacles staticObstacles,
                                     const Options &options)
    : obstacles_(std::move(obstacles)), staticObstacles_(std::move(staticObstacles)), options_(options)
{
}

void AnalyticTimedEsdf::setSlices(const std::vector<double> &times, const std::vector<double> &durations)
{
    if (times.size() != durations.size())
        throw Exception("AnalyticTimedEsdf: one duration per slice time is needed");
    for (std::size_t k = 0; k < times.size(); ++k)
    {
        if (!std::isfinite(times[k]) || !std::isfinite(durations[k]) || durations[k] < 0.0 ||
            (k > 0 && !(times[k] > times[k - 1])))
            throw Exception("AnalyticTimedEsdf: slice times must be finite and increasing, durations >= 0");
    }
    slices_.clear();
    slices_.reserve(times.size());
    for (std::size_t k = 0; k < times.size(); ++k)
    {
        Slice slice{times[k], durations[k], {}, {}};
        collectDiscs(times[k], &slice.discs);
        collectPieces(times[k], durations[k], &slice.pieces);
        slices_.push_back(std::move(slice));
    }
}

const AnalyticTimedEsdf::Slice *AnalyticTimedEsdf::findSlice(double t, double duration) const
{
    const auto it = std::lower_bound(slices_.begin(), slices_.end(), t - 1e-9,
                                     [](const Slice &slice, double time) { return slice.time < time; });
    if (it == slices_.end() || std::abs(it->time - t) > 1e-9)
        return nullptr;
    if (duration >= 0.0 && std::abs(it->duration - duration) > 1e-12)
        return nullptr;
    return &*it;
}

void AnalyticTimedEsdf::collectDiscs(double t, std::vector<Disc> *discs) const
{
    Eigen::Vector2d o;
    for (const auto &track : obstacles_.tracks())
        if (track.positionAt(t, &o))
            discs->push_back({o, track.radius()});
}

void AnalyticTimedEsdf::collectPieces(double t, double duration, std::vector<Piece> *pieces) const
{
    for (const auto &track : obstacles_.tracks())
        track.forEachMotion(t, t + duration,
                            [&](const ext::LinearMotion &motion) { pieces->emplace_back(motion, track.radius()); });
}

double AnalyticTimedEsdf::distance(const Eigen::Vector2d &p, double t, Eigen::Vector2d *gradient) const
{
    return distanceBelow(p, t, INF, gradient);
}

double AnalyticTimedEsdf::distanceBelow(const Eigen::Vector2d &p, double t, double bound,
                                        Eigen::Vector2d *gradient) const
{
    Minimum best;
    best.value = bound;
    const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
    auto visit = [&](const Eigen::Vector2d &o, double radius)
    {
        const Eigen::Vector2d d = p - o;
        // Skip the square root unless this disc can beat the best so far: |d| - r < best <=> |d|^2 < (best + r)^2.
        const double reach = best.value + radius;
        if (reach <= 0.0 || d.squaredNorm() >= reach * reach)
            return;
        const double norm = d.norm();
        best.offer(norm - radius, unitOr(d, norm), zero);
    };
    if (const Slice *slice = findSlice(t, -1.0))
    {
        for (const Disc &disc : slice->discs)
            visit(disc.position, disc.radius);
    }
    else
    {
        Eigen::Vector2d o;
        for (const auto &track : obstacles_.tracks())
            if (track.positionAt(t, &o))
                visit(o, track.radius());
    }
    if (!staticObstacles_.empty())
    {
        Eigen::Vector2d g;
        const double c = staticObstacles_.clearance(p, &g);
        best.offer(c, g, zero);
    }
    if (gradient != nullptr)
        *gradient = best.gradientPosition;
    return best.value;
}

double AnalyticTimedEsdf::staticSwept(const Eigen::Vector2d &p, const Eigen::Vector2d &v, double duration, double bound,
                                      Eigen::Vector2d *gp, Eigen::Vector2d *gv) const
{
    Minimum best;
    best.value = bound;
    const Eigen::Vector2d end = p + v * duration;
    const Eigen::Vector2d low = p.cwiseMin(end);
    const Eigen::Vector2d high = p.cwiseMax(end);
    for (const auto &polygon : staticObstacles_.polygons())
    {
        // Exact pruning by the bounding boxes: a positive gap bounds the distance from below. Boxes that overlap
        // bound nothing (the segment may enter the polygon, and its value then goes below -margin).
        const Eigen::Vector2d gap = (polygon.lowerCorner() - high).cwiseMax(low - polygon.upperCorner()).cwiseMax(0.0);
        const double gapNorm = gap.norm();
        if (gapNorm > 0.0 && gapNorm - polygon.margin() >= best.value)
            continue;
        const auto &vertices = polygon.vertices();
        const std::size_t n = vertices.size();
        double closest = INF;
        double robotParameter = 0.0;
        Eigen::Vector2d direction = Eigen::Vector2d::Zero();
        for (std::size_t i = 0; i < n; ++i)
        {
            const Eigen::Vector2d &a = vertices[i];
            const Eigen::Vector2d &b = vertices[(i + 1) % n];
            const auto c = ext::segment_distance::closestPoints(p, end, a, b);
            if (c.distance < closest)
            {
                closest = c.distance;
                robotParameter = c.s;
                direction = (p + c.s * (end - p)) - (a + c.u * (b - a));
            }
        }
        if (closest > 0.0 && !polygon.contains(p))
        {
            // Outside: the exact segment-to-polygon distance, with the envelope-theorem gradients.
            const Eigen::Vector2d normal = direction / closest;
            best.offer(closest - polygon.margin(), normal, robotParameter * duration * normal);
            continue;
        }
        // The segment enters the polygon: its deepest sampled point pushes it out.
        for (int j = 0; j <= POLYGON_SAMPLES; ++j)
        {
            const double s = duration * static_cast<double>(j) / POLYGON_SAMPLES;
            Eigen::Vector2d g;
            const double c = polygon.clearance(p + v * s, &g);
            best.offer(c, g, s * g);
        }
    }
    *gp = best.gradientPosition;
    *gv = best.gradientVelocity;
    return best.value;
}

double AnalyticTimedEsdf::sweptDistance(const Eigen::Vector2d &p, const Eigen::Vector2d &v, double t, double duration,
                                        Eigen::Vector2d *gradientPosition, Eigen::Vector2d *gradientVelocity) const
{
    return sweptDistanceBelow(p, v, t, duration, INF, gradientPosition, gradientVelocity);
}

double AnalyticTimedEsdf::sweptDistanceBelow(const Eigen::Vector2d &p, const Eigen::Vector2d &v, double t,
                                             double duration, double bound, Eigen::Vector2d *gradientPosition,
                                             Eigen::Vector2d *gradientVelocity) const
{
    Minimum best;
    best.value = bound;
    const bool segment = options_.sweptQuery == SweptQuery::SEGMENT;
    const Eigen::Vector2d robotEnd = p + v * duration;
    const Eigen::Vector2d robotMiddle = 0.5 * (p + robotEnd);
    const double robotHalf = 0.5 * v.norm() * duration;
    auto visit = [&](const Piece &piece)
    {
        const ext::LinearMotion &m = piece.motion;
        const Eigen::Vector2d &b0 = m.position;
        const Eigen::Vector2d &b1 = piece.end;
        // Exact pruning: no two points of the segments are closer than their midpoints minus both half-lengths (this
        // bounds the synchronised distance too), so an obstacle that cannot beat the best so far is skipped.
        const double reach = best.value + robotHalf + piece.half + piece.radius;
        if (reach <= 0.0 || (robotMiddle - piece.middle).squaredNorm() >= reach * reach)
            return;
        if (segment)
        {
            const auto c = ext::segment_distance::closestPoints(p, robotEnd, b0, b1);
            const double value = c.distance - piece.radius;
            if (value < best.value)
            {
                const Eigen::Vector2d d = (p + c.s * (robotEnd - p)) - (b0 + c.u * (b1 - b0));
                // Crossing segments (distance 0): push away from the obstacle's position at the robot's time.
                const Eigen::Vector2d n = c.distance > 0.0
                                              ? Eigen::Vector2d(d / c.distance)
                                              : unitOr(p - m.at(std::clamp(t, m.timeBegin, m.timeEnd)),
                                                       (p - m.at(std::clamp(t, m.timeBegin, m.timeEnd))).norm());
                best.offer(value, n, c.s * duration * n);
            }
        }
        else
        {
            const double offsetTime = m.timeBegin - t;
            const Eigen::Vector2d r = p + v * offsetTime - m.position;
            const Eigen::Vector2d w = v - m.velocity;
            const double tau = ext::relative_motion::closestApproachTime(r, w, m.timeEnd - m.timeBegin);
            const Eigen::Vector2d d = r + w * tau;
            const double norm = d.norm();
            const double value = norm - piece.radius;
            if (value < best.value)
            {
                const Eigen::Vector2d n = unitOr(d, norm);
                best.offer(value, n, (offsetTime + tau) * n);
            }
        }
    };
    if (const Slice *slice = findSlice(t, duration))
    {
        for (const Piece &piece : slice->pieces)
            visit(piece);
    }
    else
    {
        std::vector<Piece> pieces;
        collectPieces(t, duration, &pieces);
        for (const Piece &piece : pieces)
            visit(piece);
    }
    if (!staticObstacles_.empty())
    {
        Eigen::Vector2d gp;
        Eigen::Vector2d gv;
        const double c = staticSwept(p, v, duration, best.value, &gp, &gv);
        best.offer(c, gp, gv);
    }
    if (gradientPosition != nullptr)
        *gradientPosition = best.gradientPosition;
    if (gradientVelocity != nullptr)
        *gradientVelocity = best.gradientVelocity;
    return best.value;
}
}  // namespace stplan::optimization
