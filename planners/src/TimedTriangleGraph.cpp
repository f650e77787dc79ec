#include "TimedTriangleGraph.h"

#include <algorithm>
#include <cmath>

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
    : prediction_(prediction), t0_(t0), dt_(dt), slices_(std::max(1, sliceCount))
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
        const double t = sliceTime(k);
        std::vector<Eigen::Vector2d> positions;
        std::vector<int> indices;
        positions.reserve(prediction_.size());
        indices.reserve(prediction_.size());
        const auto &tracks = prediction_.tracks();
        const std::size_t hullSize = boundaryVertices_.size();
        for (std::size_t i = 0; i < tracks.size(); ++i)
        {
            Eigen::Vector2d p;
            if (!tracks[i].positionAt(t, &p))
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

bool TimedTriangleGraph::labelPosition(int label, double t, Eigen::Vector2d *p) const
{
    if (label < 0)
    {
        *p = boundaryVertices_[static_cast<std::size_t>(-1 - label)];
        return true;
    }
    return prediction_.tracks()[static_cast<std::size_t>(label)].positionAt(t, p);
}

bool TimedTriangleGraph::containsAt(const TriangleSlice::Triple &labels, double t, const Eigen::Vector2d &p) const
{
    Eigen::Vector2d a, b, c;
    if (!labelPosition(labels[0], t, &a) || !labelPosition(labels[1], t, &b) || !labelPosition(labels[2], t, &c))
        return false;
    const double area = cross(a, b, c);
    if (area == 0.0)
        return false;  // the moved triangle has collapsed
    const double sign = area > 0.0 ? 1.0 : -1.0;
    const double tolerance = -1e-9 * std::abs(area);
    return sign * cross(a, b, p) >= tolerance && sign * cross(b, c, p) >= tolerance &&
           sign * cross(c, a, p) >= tolerance;
}
}  // namespace stplan::planners::detail
