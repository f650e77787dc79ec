#include "stplan/optimization/AnalyticTimedEsdf.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stplan/world/Exception.h"
#include "stplan/world/RelativeMotion.h"
#include "stplan/world/SegmentDistance.h"

namespace stplan::optimization
{
namespace
{
constexpr double INF = std::numeric_limits<double>::infinity();
/** The side of a slice's grid cells, m (larger when the obstacles spread over more than MAX_CELLS of them). */
constexpr double GRID_CELL = 1.0;
constexpr double MAX_CELLS = 64.0;
/** Slices with at most this many obstacles are read whole: a grid would not pay for itself. */
constexpr std::size_t GRID_MINIMUM = 8;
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

AnalyticTimedEsdf::AnalyticTimedEsdf(world::MovingObstacles obstacles, world::StaticObstacles staticObstacles,
                                     const Options &options)
    : obstacles_(std::move(obstacles)), staticObstacles_(std::move(staticObstacles)), options_(options)
{
}

void AnalyticTimedEsdf::setSlices(const std::vector<double> &times, const std::vector<double> &durations)
{
    if (times.size() != durations.size())
        throw world::Exception("AnalyticTimedEsdf: one duration per slice time is needed");
    for (std::size_t k = 0; k < times.size(); ++k)
    {
        if (!std::isfinite(times[k]) || !std::isfinite(durations[k]) || durations[k] < 0.0 ||
            (k > 0 && !(times[k] > times[k - 1])))
            throw world::Exception("AnalyticTimedEsdf: slice times must be finite and increasing, durations >= 0");
    }
    slices_.clear();
    slices_.reserve(times.size());
    for (std::size_t k = 0; k < times.size(); ++k)
    {
        Slice slice{times[k], durations[k], {}, {}, {}, {}, 0.0, 0.0};
        collectDiscs(times[k], &slice.discs);
        collectPieces(times[k], durations[k], &slice.pieces);
        std::vector<Eigen::Vector2d> points;
        points.reserve(slice.discs.size());
        for (const Disc &disc : slice.discs)
        {
            points.push_back(disc.position);
            slice.largestRadius = std::max(slice.largestRadius, disc.radius);
        }
        slice.discCells.build(points, GRID_CELL);
        points.clear();
        for (const Piece &piece : slice.pieces)
        {
            points.push_back(piece.middle);
            slice.largestPieceReach = std::max(slice.largestPieceReach, piece.half + piece.radius);
        }
        slice.pieceCells.build(points, GRID_CELL);
        slices_.push_back(std::move(slice));
    }
}

void AnalyticTimedEsdf::CellIndex::build(const std::vector<Eigen::Vector2d> &points, double cellSize)
{
    count = points.size();
    start.clear();
    items.clear();
    columns = rows = 0;
    if (points.size() <= GRID_MINIMUM)
        return;  // read whole
    Eigen::Vector2d lower = points.front();
    Eigen::Vector2d upper = points.front();
    for (const auto &p : points)
    {
        lower = lower.cwiseMin(p);
        upper = upper.cwiseMax(p);
    }
    // At most MAX_CELLS cells a side: a spread-out set gets larger cells.
    const double extent = (upper - lower).maxCoeff();
    cell = std::max(cellSize, extent / MAX_CELLS);
    origin = lower;
    columns = static_cast<int>(std::floor((upper.x() - lower.x()) / cell)) + 1;
    rows = static_cast<int>(std::floor((upper.y() - lower.y()) / cell)) + 1;
    const auto cellOf = [&](const Eigen::Vector2d &p)
    {
        const int c = std::min(columns - 1, static_cast<int>(std::floor((p.x() - origin.x()) / cell)));
        const int r = std::min(rows - 1, static_cast<int>(std::floor((p.y() - origin.y()) / cell)));
        return static_cast<std::size_t>(r) * static_cast<std::size_t>(columns) + static_cast<std::size_t>(c);
    };
    start.assign(static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows) + 1, 0);
    for (const auto &p : points)
        ++start[cellOf(p) + 1];
    for (std::size_t c = 1; c < start.size(); ++c)
        start[c] += start[c - 1];
    items.resize(points.size());
    std::vector<int> next(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i)
        items[static_cast<std::size_t>(next[cellOf(points[i])]++)] = static_cast<int>(i);  // increasing per cell
}

void AnalyticTimedEsdf::CellIndex::gather(const Eigen::Vector2d &center, double radius, std::vector<int> *out) const
{
    if (!(radius >= 0.0))
        return;
    // The cells the box [center - radius, center + radius] touches, clamped to the grid (points beyond its edge
    // are in its edge cells).
    const auto range = [&](double low, double high, double from, int count, int *first, int *last)
    {
        *first = std::clamp(static_cast<int>(std::floor((low - from) / cell)), 0, count - 1);
        *last = std::clamp(static_cast<int>(std::floor((high - from) / cell)), 0, count - 1);
        return !(high < from) && !(low > from + count * cell);
    };
    int c0 = 0, c1 = 0, r0 = 0, r1 = 0;
    if (!range(center.x() - radius, center.x() + radius, origin.x(), columns, &c0, &c1) ||
        !range(center.y() - radius, center.y() + radius, origin.y(), rows, &r0, &r1))
        return;
    const std::size_t first = out->size();
    for (int r = r0; r <= r1; ++r)
    {
        const std::size_t row = static_cast<std::size_t>(r) * static_cast<std::size_t>(columns);
        for (int c = c0; c <= c1; ++c)
        {
            const std::size_t cellId = row + static_cast<std::size_t>(c);
            out->insert(out->end(), items.begin() + start[cellId], items.begin() + start[cellId + 1]);
        }
    }
    std::sort(out->begin() + static_cast<std::ptrdiff_t>(first), out->end());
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
                            [&](const world::LinearMotion &motion) { pieces->emplace_back(motion, track.radius()); });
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
        // A disc farther than bound + its radius cannot go below bound: read only the cells within reach.
        slice->discCells.forEachWithin(p, bound + slice->largestRadius,
                                       [&](std::size_t i) { visit(slice->discs[i].position, slice->discs[i].radius); });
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
            const auto c = world::segment_distance::closestPoints(p, end, a, b);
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
        const world::LinearMotion &m = piece.motion;
        const Eigen::Vector2d &b0 = m.position;
        const Eigen::Vector2d &b1 = piece.end;
        // Exact pruning: no two points of the segments are closer than their midpoints minus both half-lengths (this
        // bounds the synchronised distance too), so an obstacle that cannot beat the best so far is skipped.
        const double reach = best.value + robotHalf + piece.half + piece.radius;
        if (reach <= 0.0 || (robotMiddle - piece.middle).squaredNorm() >= reach * reach)
            return;
        if (segment)
        {
            const auto c = world::segment_distance::closestPoints(p, robotEnd, b0, b1);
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
            const double tau = world::relative_motion::closestApproachTime(r, w, m.timeEnd - m.timeBegin);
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
        // A piece whose middle is farther from the robot's than bound + both half-lengths + its radius cannot go
        // below bound: read only the cells within reach.
        slice->pieceCells.forEachWithin(robotMiddle, bound + robotHalf + slice->largestPieceReach,
                                        [&](std::size_t i) { visit(slice->pieces[i]); });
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
