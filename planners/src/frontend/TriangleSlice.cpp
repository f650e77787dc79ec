#include "frontend/TriangleSlice.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "CgalTypes.h"

namespace stplan::planners::detail
{
namespace
{
Point toPoint(const Eigen::Vector2d &p)
{
    return Point(p.x(), p.y());
}

/** How a base slice's obstacles match the new ones: kept, (vertex, place in the new obstacleIndices) of the
    obstacles in both; gone, base's vertices that are not among the new obstacles; added, places of new ones,
    increasing. */
struct ObstacleMatch
{
    std::vector<std::pair<std::size_t, std::size_t>> kept;
    std::vector<int> gone;
    std::vector<std::size_t> added;
};

/** The match of base's obstacles (labels baseObstacleIndices, vertices from boundaryCount on) to the new ones:
    base label l is new label baseToNew[l] (l itself without a table); of base obstacles that map to the same new
    one, the first is kept. */
ObstacleMatch matchObstacles(const std::vector<int> &baseObstacleIndices, std::size_t boundaryCount,
                             const std::vector<int> &obstacleIndices, const std::vector<int> *baseToNew)
{
    ObstacleMatch match;
    // The place of each new label, then each base obstacle's.
    const int largest =
        obstacleIndices.empty() ? -1 : *std::max_element(obstacleIndices.begin(), obstacleIndices.end());
    std::vector<int> placeOf(static_cast<std::size_t>(largest + 1), -1);
    for (std::size_t j = 0; j < obstacleIndices.size(); ++j)
        if (obstacleIndices[j] >= 0)
            placeOf[static_cast<std::size_t>(obstacleIndices[j])] = static_cast<int>(j);
    std::vector<char> hit(obstacleIndices.size(), 0);
    for (std::size_t i = 0; i < baseObstacleIndices.size(); ++i)
    {
        const int label = baseObstacleIndices[i];
        const int now = baseToNew == nullptr ? label
                                             : (static_cast<std::size_t>(label) < baseToNew->size()
                                                    ? (*baseToNew)[static_cast<std::size_t>(label)]
                                                    : -1);
        const int j =
            now >= 0 && static_cast<std::size_t>(now) < placeOf.size() ? placeOf[static_cast<std::size_t>(now)] : -1;
        if (j < 0 || hit[static_cast<std::size_t>(j)] != 0)
        {
            match.gone.push_back(static_cast<int>(boundaryCount + i));
            continue;
        }
        hit[static_cast<std::size_t>(j)] = 1;
        match.kept.emplace_back(boundaryCount + i, static_cast<std::size_t>(j));
    }
    for (std::size_t j = 0; j < obstacleIndices.size(); ++j)
        if (hit[j] == 0)
            match.added.push_back(j);
    return match;
}
}  // namespace

TriangleSlice::TriangleSlice(const std::vector<Eigen::Vector2d> &obstaclePositions,
                             const std::vector<int> &obstacleIndices,
                             const std::vector<Eigen::Vector2d> &boundaryVertices)
    : obstacleIndices_(obstacleIndices)
{
    const int boundaryCount = static_cast<int>(boundaryVertices.size());
    std::vector<std::pair<Point, int>> points;
    points.reserve(obstaclePositions.size() + boundaryVertices.size());
    // CGAL's vertex info is the vertex's place in labels_ / points_: the boundary first, then the obstacles.
    for (int i = 0; i < boundaryCount; ++i)
        points.emplace_back(toPoint(boundaryVertices[static_cast<std::size_t>(i)]), i);
    for (std::size_t i = 0; i < obstaclePositions.size(); ++i)
        points.emplace_back(toPoint(obstaclePositions[i]), boundaryCount + static_cast<int>(i));
    labels_.resize(points.size());
    points_.resize(points.size());
    for (int i = 0; i < boundaryCount; ++i)
    {
        labels_[static_cast<std::size_t>(i)] = -1 - i;
        points_[static_cast<std::size_t>(i)] = boundaryVertices[static_cast<std::size_t>(i)];
    }
    for (std::size_t i = 0; i < obstaclePositions.size(); ++i)
    {
        labels_[boundaryVertices.size() + i] = obstacleIndices[i];
        points_[boundaryVertices.size() + i] = obstaclePositions[i];
    }

    // Bulk insertion (spatially sorted); a point that coincides with an earlier one keeps the earlier vertex.
    Delaunay triangulation;
    triangulation.insert(points.begin(), points.end());
    everyObstacleIsAVertex_ = triangulation.number_of_vertices() == points.size();

    int id = 0;
    for (auto face = triangulation.all_faces_begin(); face != triangulation.all_faces_end(); ++face)
        face->info() = triangulation.is_infinite(face) ? -1 : id++;
    corners_.resize(static_cast<std::size_t>(id));
    neighbors_.resize(static_cast<std::size_t>(id));
    for (auto face = triangulation.finite_faces_begin(); face != triangulation.finite_faces_end(); ++face)
    {
        const auto f = static_cast<std::size_t>(face->info());
        for (int i = 0; i < 3; ++i)
        {
            corners_[f][static_cast<std::size_t>(i)] = face->vertex(i)->info();
            neighbors_[f][static_cast<std::size_t>(i)] = face->neighbor(i)->info();
        }
    }
    finish();
}

std::unique_ptr<TriangleSlice> TriangleSlice::moved(const TriangleSlice &base,
                                                    const std::vector<Eigen::Vector2d> &obstaclePositions,
                                                    const std::vector<int> &obstacleIndices)
{
    return movedFrom(base, obstaclePositions, obstacleIndices, nullptr);
}

std::unique_ptr<TriangleSlice> TriangleSlice::moved(const TriangleSlice &base,
                                                    const std::vector<Eigen::Vector2d> &obstaclePositions,
                                                    const std::vector<int> &obstacleIndices,
                                                    const std::vector<int> &baseToNew)
{
    return movedFrom(base, obstaclePositions, obstacleIndices, &baseToNew);
}

std::unique_ptr<TriangleSlice> TriangleSlice::movedFrom(const TriangleSlice &base,
                                                        const std::vector<Eigen::Vector2d> &obstaclePositions,
                                                        const std::vector<int> &obstacleIndices,
                                                        const std::vector<int> *baseToNew)
{
    if (!base.everyObstacleIsAVertex_ || obstaclePositions.size() != obstacleIndices.size())
        return nullptr;
    const std::size_t boundaryCount = base.points_.size() - base.obstacleIndices_.size();
    ObstacleMatch match = matchObstacles(base.obstacleIndices_, boundaryCount, obstacleIndices, baseToNew);

    // Obstacles that are gone are removed at base's positions, where the triangulation is valid; the others move.
    std::vector<char> reinserted(base.points_.size(), 0);
    // Where each re-inserted vertex was removed (the face its three last faces merged into): near its new place.
    std::vector<int> removedAt(base.points_.size(), -1);
    std::unique_ptr<TriangleSlice> slice =
        movedVertices(base, obstaclePositions, obstacleIndices, match.gone, match.kept, &reinserted, &removedAt);
    if (!slice)
        return nullptr;
    if (!slice->insertMoved(obstaclePositions, obstacleIndices, match.kept, reinserted, removedAt, &match.added))
        return nullptr;
    slice->renumberMoved(base.points_.size(), boundaryCount, !match.gone.empty(), match.kept, reinserted, match.added);
    slice->finish();
    return slice;
}

std::unique_ptr<TriangleSlice> TriangleSlice::movedVertices(
    const TriangleSlice &base, const std::vector<Eigen::Vector2d> &obstaclePositions,
    const std::vector<int> &obstacleIndices, const std::vector<int> &gone,
    const std::vector<std::pair<std::size_t, std::size_t>> &kept, std::vector<char> *reinserted,
    std::vector<int> *removedAt)
{
    const std::size_t boundaryCount = base.points_.size() - base.obstacleIndices_.size();
    // A face that would be inverted or flat at the new positions cannot be repaired by flips: its obstacles are
    // removed too (at base's positions) and inserted again at their new ones, and the move is tried again.
    std::unique_ptr<TriangleSlice> slice;
    constexpr int ATTEMPTS = 4;
    for (int attempt = 0;; ++attempt)
    {
        if (attempt == ATTEMPTS)
            return nullptr;
        slice.reset(new TriangleSlice());
        slice->obstacleIndices_ = obstacleIndices;
        slice->labels_ = base.labels_;
        slice->points_ = base.points_;
        slice->corners_ = base.corners_;
        slice->neighbors_ = base.neighbors_;
        if (!gone.empty() || std::any_of(reinserted->begin(), reinserted->end(), [](char r) { return r != 0; }))
        {
            // A face of every vertex, kept up to date by the flips and merges of removeVertex.
            slice->vertexFace_.assign(slice->points_.size(), -1);
            for (std::size_t f = 0; f < slice->corners_.size(); ++f)
                for (const int v : slice->corners_[f])
                    slice->vertexFace_[static_cast<std::size_t>(v)] = static_cast<int>(f);
        }
        for (const int v : gone)
            if (slice->removeVertex(v) < 0)
                return nullptr;
        for (const auto &[v, j] : kept)
            if ((*reinserted)[v] != 0 && ((*removedAt)[v] = slice->removeVertex(static_cast<int>(v))) < 0)
                return nullptr;
        for (const auto &[v, j] : kept)
            if ((*reinserted)[v] == 0)
            {
                slice->points_[v] = obstaclePositions[j];
                slice->labels_[v] = obstacleIndices[j];
            }
        if (!slice->markInvertedFaces(boundaryCount, reinserted))
            return slice;
    }
}

bool TriangleSlice::markInvertedFaces(std::size_t boundaryCount, std::vector<char> *reinserted) const
{
    bool inverted = false;
    for (const auto &c : corners_)
        if (c[0] >= 0 && !leftTurn(c[0], c[1], c[2]))
        {
            inverted = true;
            for (const int v : c)
                if (static_cast<std::size_t>(v) >= boundaryCount)
                    (*reinserted)[static_cast<std::size_t>(v)] = 1;
        }
    return inverted;
}

bool TriangleSlice::insertMoved(const std::vector<Eigen::Vector2d> &obstaclePositions,
                                const std::vector<int> &obstacleIndices,
                                const std::vector<std::pair<std::size_t, std::size_t>> &kept,
                                const std::vector<char> &reinserted, const std::vector<int> &removedAt,
                                std::vector<std::size_t> *added)
{
    vertexFace_.clear();  // only removals need it
    std::vector<int> hints(added->size(), -1);
    for (const auto &[v, j] : kept)
        if (reinserted[v] != 0)
        {
            added->push_back(j);
            hints.push_back(removedAt[v]);
        }
    for (std::size_t m = 0; m < added->size(); ++m)
        if (!insertVertex(obstacleIndices[(*added)[m]], obstaclePositions[(*added)[m]], hints[m]))
            return false;
    return restoreDelaunay();
}

void TriangleSlice::renumberMoved(std::size_t basePointCount, std::size_t boundaryCount, bool anyGone,
                                  const std::vector<std::pair<std::size_t, std::size_t>> &kept,
                                  const std::vector<char> &reinserted, const std::vector<std::size_t> &added)
{
    const bool inPlace =
        std::all_of(kept.begin(), kept.end(),
                    [&](const std::pair<std::size_t, std::size_t> &k) { return k.first == boundaryCount + k.second; });
    if (!anyGone && added.empty() && inPlace)
        return;
    // Number the vertices boundary first, then by their place among the new obstacles; inserted vertices were
    // appended in the order of added.
    std::vector<int> vertexId(points_.size(), -1);
    for (std::size_t v = 0; v < boundaryCount; ++v)
        vertexId[v] = static_cast<int>(v);
    for (const auto &[v, j] : kept)
        if (reinserted[v] == 0)
            vertexId[v] = static_cast<int>(boundaryCount + j);
    for (std::size_t m = 0; m < added.size(); ++m)
        vertexId[basePointCount + m] = static_cast<int>(boundaryCount + added[m]);
    compact(vertexId);
}

bool TriangleSlice::inCircle(int a, int b, int c, int d) const
{
    // Shewchuk's first stage: the determinant in doubles, and a bound on its rounding error ("Adaptive precision
    // floating-point arithmetic and fast robust geometric predicates", 1997, incircle, bound A). Where the sign is
    // not certain (near-cocircular vertices), CGAL's exact predicate decides.
    const Eigen::Vector2d &pa = points_[static_cast<std::size_t>(a)];
    const Eigen::Vector2d &pb = points_[static_cast<std::size_t>(b)];
    const Eigen::Vector2d &pc = points_[static_cast<std::size_t>(c)];
    const Eigen::Vector2d &pd = points_[static_cast<std::size_t>(d)];
    const double adx = pa.x() - pd.x(), ady = pa.y() - pd.y();
    const double bdx = pb.x() - pd.x(), bdy = pb.y() - pd.y();
    const double cdx = pc.x() - pd.x(), cdy = pc.y() - pd.y();
    const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
    const double cdxady = cdx * ady, adxcdy = adx * cdy;
    const double adxbdy = adx * bdy, bdxady = bdx * ady;
    const double alift = adx * adx + ady * ady;
    const double blift = bdx * bdx + bdy * bdy;
    const double clift = cdx * cdx + cdy * cdy;
    const double det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
    const double permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * alift +
                             (std::abs(cdxady) + std::abs(adxcdy)) * blift +
                             (std::abs(adxbdy) + std::abs(bdxady)) * clift;
    constexpr double epsilon = std::numeric_limits<double>::epsilon() / 2.0;  // 2^-53, as in Shewchuk's paper
    constexpr double boundA = (10.0 + 96.0 * epsilon) * epsilon;
    const double bound = boundA * permanent;
    // Far from underflow the bound holds; below it (or with non-finite input) ask the exact predicate.
    if (permanent > 1e-200 && std::isfinite(permanent))
    {
        if (det > bound)
            return true;
        if (det < -bound)
            return false;
    }
    return Kernel::Side_of_oriented_circle_2()(toPoint(pa), toPoint(pb), toPoint(pc), toPoint(pd)) ==
           CGAL::ON_POSITIVE_SIDE;
}

int TriangleSlice::side(int a, int b, const Eigen::Vector2d &p) const
{
    const CGAL::Orientation o = Kernel::Orientation_2()(toPoint(points_[static_cast<std::size_t>(a)]),
                                                        toPoint(points_[static_cast<std::size_t>(b)]), toPoint(p));
    return o == CGAL::LEFT_TURN ? 1 : (o == CGAL::RIGHT_TURN ? -1 : 0);
}

void TriangleSlice::finish()
{
    // Every face starts at its smallest label (the order stays counterclockwise), so that a face lists its corners
    // and neighbours the same way however the slice was built.
    vertices_.resize(corners_.size());
    for (std::size_t f = 0; f < corners_.size(); ++f)
    {
        auto &c = corners_[f];
        auto &n = neighbors_[f];
        const auto label = [&](std::size_t i) { return labels_[static_cast<std::size_t>(c[i])]; };
        const std::size_t first = label(0) < label(1) ? (label(0) < label(2) ? 0 : 2) : (label(1) < label(2) ? 1 : 2);
        if (first != 0)
        {
            const std::size_t second = (first + 1) % 3, third = (first + 2) % 3;
            c = {c[first], c[second], c[third]};
            n = {n[first], n[second], n[third]};
        }
        vertices_[f] = {labels_[static_cast<std::size_t>(c[0])], labels_[static_cast<std::size_t>(c[1])],
                        labels_[static_cast<std::size_t>(c[2])]};
    }
}

int TriangleSlice::locate(const Eigen::Vector2d &p, int hint) const
{
    if (corners_.empty())
        return -1;
    // A visibility walk: cross any edge that has p strictly on its far side. It ends in a Delaunay triangulation;
    // the step bound and the scan below only guard against the unforeseen.
    int f = hint >= 0 && hint < faceCount() ? hint : 0;
    while (f < faceCount() && corners_[static_cast<std::size_t>(f)][0] < 0)
        ++f;  // a dead face, while moved() removes vertices
    if (f == faceCount())
        return -1;
    const int maxSteps = 4 * faceCount() + 8;
    for (int step = 0; step < maxSteps; ++step)
    {
        const auto &c = corners_[static_cast<std::size_t>(f)];
        int next = f;
        for (std::size_t k = 0; k < 3 && next == f; ++k)
        {
            const std::size_t i = (k + static_cast<std::size_t>(step)) % 3;
            if (side(c[(i + 1) % 3], c[(i + 2) % 3], p) < 0)
                next = neighbors_[static_cast<std::size_t>(f)][i];
        }
        if (next == f)
            return f;
        if (next < 0)
            return -1;  // beyond a hull edge
        f = next;
    }
    for (int face = 0; face < faceCount(); ++face)
    {
        const auto &c = corners_[static_cast<std::size_t>(face)];
        if (c[0] < 0)
            continue;
        bool inside = true;
        for (std::size_t i = 0; i < 3 && inside; ++i)
            inside = side(c[(i + 1) % 3], c[(i + 2) % 3], p) >= 0;
        if (inside)
            return face;
    }
    return -1;
}
}  // namespace stplan::planners::detail
