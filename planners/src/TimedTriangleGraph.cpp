#include "TimedTriangleGraph.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stplan::planners::detail
{
namespace
{
Point toPoint(const Eigen::Vector2d &p)
{
    return Point(p.x(), p.y());
}

double cross(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c)
{
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

/** Number of vertices of the polygon that circumscribes a circular workspace. */
constexpr int CIRCLE_VERTICES = 12;
/** How far the boundary vertices stand outside the workspace, m, so that its border is strictly inside the hull. */
constexpr double HULL_MARGIN = 0.05;
}  // namespace

TriangleSlice::TriangleSlice(const std::vector<Eigen::Vector2d> &obstaclePositions,
                             const std::vector<int> &obstacleIndices,
                             const std::vector<Eigen::Vector2d> &boundaryVertices)
{
    std::vector<std::pair<Point, int>> points;
    points.reserve(obstaclePositions.size() + boundaryVertices.size());
    for (std::size_t i = 0; i < boundaryVertices.size(); ++i)
        points.emplace_back(toPoint(boundaryVertices[i]), -1 - static_cast<int>(i));
    for (std::size_t i = 0; i < obstaclePositions.size(); ++i)
        points.emplace_back(toPoint(obstaclePositions[i]), obstacleIndices[i]);
    // Bulk insertion (spatially sorted); a point that coincides with an earlier one keeps the earlier label.
    triangulation_.insert(points.begin(), points.end());

    int id = 0;
    for (auto face = triangulation_.all_faces_begin(); face != triangulation_.all_faces_end(); ++face)
        face->info() = triangulation_.is_infinite(face) ? -1 : id++;
    faces_.resize(id);
    neighbors_.resize(id);
    vertices_.resize(id);
    gateWidths_.resize(id);
    vertexPositions_.resize(id);
    for (auto face = triangulation_.finite_faces_begin(); face != triangulation_.finite_faces_end(); ++face)
    {
        const int f = face->info();
        faces_[f] = face;
        for (int i = 0; i < 3; ++i)
        {
            const auto &point = face->vertex(i)->point();
            vertices_[f][i] = face->vertex(i)->info();
            vertexPositions_[f][i] = Eigen::Vector2d(point.x(), point.y());
            neighbors_[f][i] = face->neighbor(i)->info();
        }
        for (int i = 0; i < 3; ++i)
            gateWidths_[f][i] = (vertexPositions_[f][(i + 1) % 3] - vertexPositions_[f][(i + 2) % 3]).norm();
    }
}

int TriangleSlice::locate(const Eigen::Vector2d &p, int hint) const
{
    Delaunay::Locate_type type;
    int index = 0;
    const auto start = hint >= 0 && hint < faceCount() ? faces_[hint] : Delaunay::Face_handle();
    const auto face = triangulation_.locate(toPoint(p), type, index, start);
    if (type == Delaunay::OUTSIDE_CONVEX_HULL || type == Delaunay::OUTSIDE_AFFINE_HULL || face == nullptr)
        return -1;
    if (triangulation_.is_infinite(face))
    {
        // On a hull edge or vertex CGAL may answer with an infinite face: take a finite one through that feature.
        for (int i = 0; i < 3; ++i)
            if (!triangulation_.is_infinite(face->neighbor(i)))
                return face->neighbor(i)->info();
        return -1;
    }
    return face->info();
}

TimedTriangleGraph::TimedTriangleGraph(const ext::MovingObstacles &prediction, const ext::WorkspaceBoundary &boundary,
                                       double t0, double dt, int sliceCount)
    : prediction_(prediction), t0_(t0), dt_(dt), slices_(std::max(1, sliceCount)), positions_(slices_.size())
{
    if (boundary.shape() == ext::WorkspaceBoundary::Shape::CIRCLE)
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
    hullLower_ = boundaryVertices_.front();
    hullUpper_ = boundaryVertices_.front();
    for (const auto &v : boundaryVertices_)
    {
        hullLower_ = hullLower_.cwiseMin(v);
        hullUpper_ = hullUpper_.cwiseMax(v);
    }
}

int TimedTriangleGraph::sliceAt(double t) const
{
    const long k = std::lround((t - t0_) / dt_);
    return static_cast<int>(std::clamp<long>(k, 0, sliceCount() - 1));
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
            // Strictly inside the convex boundary polygon, so the hull stays the boundary polygon.
            bool inside = true;
            for (std::size_t j = 0; j < hullSize && inside; ++j)
                inside = cross(boundaryVertices_[j], boundaryVertices_[(j + 1) % hullSize], p) > 1e-9;
            if (!inside)
                continue;
            positions.push_back(p);
            indices.push_back(static_cast<int>(i));
        }
        slot = std::make_unique<TriangleSlice>(positions, indices, boundaryVertices_);
    }
    return *slot;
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

bool TimedTriangleGraph::containsAt(const TriangleSlice::Triple &labels, int k, const Eigen::Vector2d &p)
{
    const std::vector<Eigen::Vector2d> &positions = positionsAt(k);
    std::array<Eigen::Vector2d, 3> corner;
    for (int i = 0; i < 3; ++i)
    {
        corner[i] = labels[i] < 0 ? boundaryVertices_[static_cast<std::size_t>(-1 - labels[i])]
                                  : positions[static_cast<std::size_t>(labels[i])];
        if (!corner[i].allFinite())
            return false;  // the obstacle is absent then
    }
    const double area = cross(corner[0], corner[1], corner[2]);
    if (area == 0.0)
        return false;  // the moved triangle has collapsed
    const double sign = area > 0.0 ? 1.0 : -1.0;
    const double tolerance = -1e-9 * std::abs(area);
    return sign * cross(corner[0], corner[1], p) >= tolerance && sign * cross(corner[1], corner[2], p) >= tolerance &&
           sign * cross(corner[2], corner[0], p) >= tolerance;
}
}  // namespace stplan::planners::detail
