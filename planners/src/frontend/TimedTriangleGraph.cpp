#include "frontend/TimedTriangleGraph.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stplan::planners::detail
{
namespace
{
double cross(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c)
{
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

/** Number of vertices of the polygon that circumscribes a circular workspace. */
constexpr int CIRCLE_VERTICES = 12;
/** How many slices away a built slice may be for a new slice to be moved from it (TimedTriangleGraph::slice). */
constexpr int MOVE_REACH = 3;
/** How far the boundary vertices stand outside the workspace, m, so that its border is strictly inside the hull. */
constexpr double HULL_MARGIN = 0.05;
}  // namespace

TimedTriangleGraph::TimedTriangleGraph(const world::MovingObstacles &prediction,
                                       const world::WorkspaceBoundary &boundary, double t0, double dt, int sliceCount)
    : prediction_(prediction), t0_(t0), dt_(dt), slices_(std::max(1, sliceCount)), positions_(slices_.size())
{
    if (boundary.shape() == world::WorkspaceBoundary::Shape::CIRCLE)
    {
        const double pi = std::acos(-1.0);
        const double r = (boundary.radius() + HULL_MARGIN) / std::cos(pi / CIRCLE_VERTICES);
        for (int i = 0; i < CIRCLE_VERTICES; ++i)
        {
            const double a = 2.0 * pi * i / CIRCLE_VERTICES;
            boundaryVertices_.push_back(boundary.center() + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
        }
    }
    else
    {
        const Eigen::Vector2d lo = boundary.lowerCorner() - Eigen::Vector2d::Constant(HULL_MARGIN);
        const Eigen::Vector2d hi = boundary.upperCorner() + Eigen::Vector2d::Constant(HULL_MARGIN);
        boundaryVertices_ = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
    }
    // A circle around the polygon's centroid of vertices inside which cross(edge, p) > 1e-9 for every edge: the
    // inscribed radius less 1e-6 m, where every edge is longer than 1 mm (1e-6 m of distance is then more than
    // 1e-9 of cross product). Without such edges, no circle.
    hullCenter_ = Eigen::Vector2d::Zero();
    for (const auto &v : boundaryVertices_)
        hullCenter_ += v;
    hullCenter_ /= static_cast<double>(boundaryVertices_.size());
    double inscribed = std::numeric_limits<double>::infinity();
    double shortestEdge = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < boundaryVertices_.size(); ++j)
    {
        const Eigen::Vector2d &a = boundaryVertices_[j];
        const Eigen::Vector2d &b = boundaryVertices_[(j + 1) % boundaryVertices_.size()];
        shortestEdge = std::min(shortestEdge, (b - a).norm());
        inscribed = std::min(inscribed, cross(a, b, hullCenter_) / (b - a).norm());
    }
    const double surelyInside = shortestEdge > 1e-3 ? inscribed - 1e-6 : 0.0;
    surelyInsideSquared_ = surelyInside > 0.0 ? surelyInside * surelyInside : 0.0;
    hullLower_ = boundaryVertices_.front();
    hullUpper_ = boundaryVertices_.front();
    for (const auto &v : boundaryVertices_)
    {
        hullLower_ = hullLower_.cwiseMin(v);
        hullUpper_ = hullUpper_.cwiseMax(v);
    }
}

const TriangleSlice &TimedTriangleGraph::slice(int k)
{
    auto &slot = slices_[k];
    if (!slot)
    {
        const std::vector<Eigen::Vector2d> &all = positionsAt(k);
        std::vector<Eigen::Vector2d> positions;
        std::vector<int> indices;
        positions.reserve(all.size());
        indices.reserve(all.size());
        const std::size_t hullSize = boundaryVertices_.size();
        for (std::size_t i = 0; i < all.size(); ++i)
        {
            const Eigen::Vector2d &p = all[i];
            if (!p.allFinite())
                continue;
            if ((p.array() <= hullLower_.array()).any() || (p.array() >= hullUpper_.array()).any())
                continue;
            // Strictly inside the convex boundary polygon, so the hull stays the boundary polygon. Well inside its
            // inscribed circle every edge test passes.
            bool inside = (p - hullCenter_).squaredNorm() < surelyInsideSquared_;
            for (std::size_t j = 0; j < hullSize && !inside; ++j)
            {
                if (cross(boundaryVertices_[j], boundaryVertices_[(j + 1) % hullSize], p) <= 1e-9)
                    break;
                inside = j + 1 == hullSize;
            }
            if (!inside)
                continue;
            positions.push_back(p);
            indices.push_back(static_cast<int>(i));
        }
        // Moved from the built slice nearest in time, of this graph or of the archived call, at most MOVE_REACH
        // slices away (positions change little between slices, and a prediction little between calls), else
        // triangulated anew: over longer steps, repairs cost more than a new triangulation. Of two equally near,
        // this graph's.
        const TriangleSlice *base = nullptr;
        double baseDistance = std::numeric_limits<double>::infinity();
        for (int d = 1; d <= MOVE_REACH && base == nullptr; ++d)
            for (const int j : {k - d, k + d})
                if (base == nullptr && j >= 0 && j < sliceCount() && slices_[static_cast<std::size_t>(j)])
                {
                    base = slices_[static_cast<std::size_t>(j)].get();
                    baseDistance = d * dt_;
                }
        const TriangleSlice *archived = nullptr;
        if (archive_ != nullptr)
        {
            const double t = sliceTime(k);
            double nearest = std::min(baseDistance, (MOVE_REACH + 0.5) * dt_);
            for (std::size_t j = 0; j < archive_->times.size(); ++j)
                if (std::abs(archive_->times[j] - t) < nearest - 1e-9)
                {
                    nearest = std::abs(archive_->times[j] - t);
                    archived = archive_->slices[j].get();
                }
        }
        if (archived != nullptr)
            slot = TriangleSlice::moved(*archived, positions, indices, archiveToNew_);
        if (!slot && base != nullptr)
            slot = TriangleSlice::moved(*base, positions, indices);
        movedSlices_ += slot ? 1 : 0;
        if (!slot)
            slot = std::make_unique<TriangleSlice>(positions, indices, boundaryVertices_);
        ++builtSlices_;
    }
    return *slot;
}

void TimedTriangleGraph::useArchive(const SliceArchive *archive)
{
    archive_ = nullptr;
    archiveToNew_.clear();
    if (archive == nullptr || archive->slices.empty() || archive->boundaryVertices != boundaryVertices_)
        return;
    // Labels of that call to labels of this one, by track id; a repeated id on either side matches nothing.
    std::vector<std::pair<int, int>> now;  // (id, label)
    now.reserve(prediction_.size());
    for (std::size_t i = 0; i < prediction_.size(); ++i)
        now.emplace_back(prediction_.tracks()[i].id(), static_cast<int>(i));
    std::sort(now.begin(), now.end());
    for (std::size_t i = 1; i < now.size(); ++i)
        if (now[i].first == now[i - 1].first)
            return;
    std::vector<int> sortedIds = archive->ids;
    std::sort(sortedIds.begin(), sortedIds.end());
    if (std::adjacent_find(sortedIds.begin(), sortedIds.end()) != sortedIds.end())
        return;
    archiveToNew_.assign(archive->ids.size(), -1);
    for (std::size_t l = 0; l < archive->ids.size(); ++l)
    {
        const auto found = std::lower_bound(now.begin(), now.end(), std::make_pair(archive->ids[l], -1));
        if (found != now.end() && found->first == archive->ids[l])
            archiveToNew_[l] = found->second;
    }
    archive_ = archive;
}

void TimedTriangleGraph::archiveInto(SliceArchive *archive)
{
    archive->boundaryVertices = boundaryVertices_;
    archive->ids.resize(prediction_.size());
    for (std::size_t i = 0; i < prediction_.size(); ++i)
        archive->ids[i] = prediction_.tracks()[i].id();
    archive->times.clear();
    archive->slices.clear();
    for (std::size_t k = 0; k < slices_.size(); ++k)
        if (slices_[k])
        {
            archive->times.push_back(sliceTime(static_cast<int>(k)));
            archive->slices.push_back(std::move(slices_[k]));
        }
    archive_ = nullptr;
}

const std::vector<Eigen::Vector2d> &TimedTriangleGraph::positionsAt(int k)
{
    auto &positions = positions_[static_cast<std::size_t>(k)];
    if (positions.empty() && !prediction_.empty())
    {
        const double t = sliceTime(k);
        positions.resize(prediction_.size());
        for (std::size_t i = 0; i < prediction_.size(); ++i)
            if (!prediction_.tracks()[i].positionAt(t, &positions[i]))
                positions[i] = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
    }
    return positions;
}

TimedTriangleGraph::MovedFace TimedTriangleGraph::movedFace(const TriangleSlice::Triple &labels, int k)
{
    const std::vector<Eigen::Vector2d> &positions = positionsAt(k);
    MovedFace face;
    for (std::size_t i = 0; i < 3; ++i)
    {
        face.corner[i] = labels[i] < 0 ? boundaryVertices_[static_cast<std::size_t>(-1 - labels[i])]
                                       : positions[static_cast<std::size_t>(labels[i])];
        if (!face.corner[i].allFinite())
            return face;  // the obstacle is absent then
    }
    const double area = cross(face.corner[0], face.corner[1], face.corner[2]);
    if (area == 0.0)
        return face;  // the moved triangle has collapsed
    face.sign = area > 0.0 ? 1.0 : -1.0;
    face.tolerance = -1e-9 * std::abs(area);
    face.valid = true;
    return face;
}
}  // namespace stplan::planners::detail
