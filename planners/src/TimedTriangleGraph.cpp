#include "TimedTriangleGraph.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "CgalTypes.h"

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
/** How many slices away a built slice may be for a new slice to be moved from it (TimedTriangleGraph::slice). */
constexpr int MOVE_REACH = 3;
/** How far the boundary vertices stand outside the workspace, m, so that its border is strictly inside the hull. */
constexpr double HULL_MARGIN = 0.05;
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
    // kept: (vertex, place in obstacleIndices) of the obstacles in both; gone: base's vertices that are not among
    // the new obstacles; added: places of new ones, increasing.
    std::vector<std::pair<std::size_t, std::size_t>> kept;
    std::vector<int> gone;
    std::vector<std::size_t> added;
    {
        // Base label l is new label baseToNew[l] (l itself without a table); the place of each new label, then
        // each base obstacle's.
        const int largest =
            obstacleIndices.empty() ? -1 : *std::max_element(obstacleIndices.begin(), obstacleIndices.end());
        std::vector<int> placeOf(static_cast<std::size_t>(largest + 1), -1);
        for (std::size_t j = 0; j < obstacleIndices.size(); ++j)
            if (obstacleIndices[j] >= 0)
                placeOf[static_cast<std::size_t>(obstacleIndices[j])] = static_cast<int>(j);
        std::vector<char> hit(obstacleIndices.size(), 0);
        for (std::size_t i = 0; i < base.obstacleIndices_.size(); ++i)
        {
            const int label = base.obstacleIndices_[i];
            const int now = baseToNew == nullptr ? label
                                                 : (static_cast<std::size_t>(label) < baseToNew->size()
                                                        ? (*baseToNew)[static_cast<std::size_t>(label)]
                                                        : -1);
            const int j = now >= 0 && static_cast<std::size_t>(now) < placeOf.size()
                              ? placeOf[static_cast<std::size_t>(now)]
                              : -1;
            if (j < 0 || hit[static_cast<std::size_t>(j)] != 0)
            {
                gone.push_back(static_cast<int>(boundaryCount + i));
                continue;
            }
            hit[static_cast<std::size_t>(j)] = 1;
            kept.emplace_back(boundaryCount + i, static_cast<std::size_t>(j));
        }
        for (std::size_t j = 0; j < obstacleIndices.size(); ++j)
            if (hit[j] == 0)
                added.push_back(j);
    }

    // Obstacles that are gone are removed at base's positions, where the triangulation is valid; the others move.
    // A face that would be inverted or flat at the new positions cannot be repaired by flips: its obstacles are
    // removed too (at base's positions) and inserted again at their new ones, and the move is tried again.
    std::vector<char> reinserted(base.points_.size(), 0);
    // Where each re-inserted vertex was removed (the face its three last faces merged into): near its new place.
    std::vector<int> removedAt(base.points_.size(), -1);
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
        if (!gone.empty() || std::any_of(reinserted.begin(), reinserted.end(), [](char r) { return r != 0; }))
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
            if (reinserted[v] != 0 && (removedAt[v] = slice->removeVertex(static_cast<int>(v))) < 0)
                return nullptr;
        for (const auto &[v, j] : kept)
            if (reinserted[v] == 0)
            {
                slice->points_[v] = obstaclePositions[j];
                slice->labels_[v] = obstacleIndices[j];
            }
        bool inverted = false;
        for (const auto &c : slice->corners_)
            if (c[0] >= 0 && !slice->leftTurn(c[0], c[1], c[2]))
            {
                inverted = true;
                for (const int v : c)
                    if (static_cast<std::size_t>(v) >= boundaryCount)
                        reinserted[static_cast<std::size_t>(v)] = 1;
            }
        if (!inverted)
            break;
    }
    slice->vertexFace_.clear();  // only removals need it
    std::vector<int> hints(added.size(), -1);
    for (const auto &[v, j] : kept)
        if (reinserted[v] != 0)
        {
            added.push_back(j);
            hints.push_back(removedAt[v]);
        }
    for (std::size_t m = 0; m < added.size(); ++m)
        if (!slice->insertVertex(obstacleIndices[added[m]], obstaclePositions[added[m]], hints[m]))
            return nullptr;
    if (!slice->restoreDelaunay())
        return nullptr;
    const bool inPlace =
        std::all_of(kept.begin(), kept.end(),
                    [&](const std::pair<std::size_t, std::size_t> &k) { return k.first == boundaryCount + k.second; });
    if (!gone.empty() || !added.empty() || !inPlace)
    {
        // Number the vertices boundary first, then by their place among the new obstacles; inserted vertices
        // were appended in the order of added.
        std::vector<int> vertexId(slice->points_.size(), -1);
        for (std::size_t v = 0; v < boundaryCount; ++v)
            vertexId[v] = static_cast<int>(v);
        for (const auto &[v, j] : kept)
            if (reinserted[v] == 0)
                vertexId[v] = static_cast<int>(boundaryCount + j);
        for (std::size_t m = 0; m < added.size(); ++m)
            vertexId[base.points_.size() + m] = static_cast<int>(boundaryCount + added[m]);
        slice->compact(vertexId);
    }
    slice->finish();
    return slice;
}

bool TriangleSlice::flipIfConvex(int f, int i)
{
    const int g = neighbors_[static_cast<std::size_t>(f)][static_cast<std::size_t>(i)];
    if (g < 0)
        return false;
    const auto &cf = corners_[static_cast<std::size_t>(f)];
    const int a = cf[static_cast<std::size_t>(i)];
    const int b = cf[static_cast<std::size_t>((i + 1) % 3)];
    const int c = cf[static_cast<std::size_t>((i + 2) % 3)];
    const int d = corners_[static_cast<std::size_t>(g)][static_cast<std::size_t>(cornerFacing(g, f))];
    if (!leftTurn(a, b, d) || !leftTurn(a, d, c))
        return false;
    flip(f, i);
    return true;
}

int TriangleSlice::removeVertex(int v)
{
    std::vector<std::pair<int, int>> star;  // (face, corner of v), counterclockwise around v
    for (;;)
    {
        star.clear();
        const int first = vertexFace_[static_cast<std::size_t>(v)];
        const auto &corners = corners_[static_cast<std::size_t>(first)];
        if (corners[0] != v && corners[1] != v && corners[2] != v)
            return -1;  // not kept up to date: cannot happen
        int f = first;
        do
        {
            const auto &c = corners_[static_cast<std::size_t>(f)];
            const int i = c[0] == v ? 0 : (c[1] == v ? 1 : 2);
            star.emplace_back(f, i);
            // The next face counterclockwise is across the edge from v to its corner i + 2.
            f = neighbors_[static_cast<std::size_t>(f)][static_cast<std::size_t>((i + 1) % 3)];
            if (f < 0 || star.size() > corners_.size())
                return -1;  // v is on the hull
        } while (f != first);
        if (star.size() <= 3)
            break;
        bool flipped = false;
        for (const auto &[face, i] : star)
            if (flipIfConvex(face, (i + 2) % 3))  // the edge from v to its corner i + 1
            {
                flipped = true;
                break;
            }
        if (!flipped)
            return -1;
    }
    if (star.size() != 3)
        return -1;
    // v has three faces (v, p_k, q_k); their outer edges p_k q_k bound the one face that replaces them.
    std::array<int, 3> ring{};
    std::array<int, 3> outer{};
    for (std::size_t k = 0; k < 3; ++k)
    {
        const auto [face, i] = star[k];
        ring[k] = corners_[static_cast<std::size_t>(face)][static_cast<std::size_t>((i + 1) % 3)];
        outer[k] = neighbors_[static_cast<std::size_t>(face)][static_cast<std::size_t>(i)];
    }
    if (!leftTurn(ring[0], ring[1], ring[2]))
        return -1;
    const int kept = star[0].first;
    // Face (ring0, ring1, ring2): the edge opposite ring0 is ring1 ring2, the outer edge of star face 1.
    corners_[static_cast<std::size_t>(kept)] = ring;
    for (const int u : ring)
        vertexFace_[static_cast<std::size_t>(u)] = kept;
    neighbors_[static_cast<std::size_t>(kept)] = {outer[1], outer[2], outer[0]};
    for (std::size_t k = 1; k < 3; ++k)
    {
        const int dead = star[k].first;
        repoint(outer[k], dead, kept);
        corners_[static_cast<std::size_t>(dead)] = {-1, -1, -1};
        neighbors_[static_cast<std::size_t>(dead)] = {-1, -1, -1};
    }
    return kept;
}

bool TriangleSlice::insertVertex(int label, const Eigen::Vector2d &p, int hint)
{
    const int f = locate(p, hint);
    if (f < 0)
        return false;
    const auto c = corners_[static_cast<std::size_t>(f)];
    const auto n = neighbors_[static_cast<std::size_t>(f)];
    for (std::size_t i = 0; i < 3; ++i)
        if (side(c[(i + 1) % 3], c[(i + 2) % 3], p) <= 0)
            return false;  // on an edge or a vertex
    const int v = static_cast<int>(points_.size());
    labels_.push_back(label);
    points_.push_back(p);
    // (a, b, c) becomes (a, b, v), (b, c, v) and (c, a, v).
    const int g1 = faceCount();
    const int g2 = g1 + 1;
    corners_[static_cast<std::size_t>(f)] = {c[0], c[1], v};
    neighbors_[static_cast<std::size_t>(f)] = {g1, g2, n[2]};
    corners_.push_back({c[1], c[2], v});
    neighbors_.push_back({g2, f, n[0]});
    corners_.push_back({c[2], c[0], v});
    neighbors_.push_back({f, g1, n[1]});
    repoint(n[0], f, g1);
    repoint(n[1], f, g2);
    return true;
}

void TriangleSlice::compact(const std::vector<int> &vertexId)
{
    // Faces: the live ones, in their order.
    std::vector<int> faceId(corners_.size(), -1);
    int live = 0;
    for (std::size_t f = 0; f < corners_.size(); ++f)
        if (corners_[f][0] >= 0)
            faceId[f] = live++;
    const std::size_t vertexCount =
        labels_.size() - static_cast<std::size_t>(std::count(vertexId.begin(), vertexId.end(), -1));
    std::vector<int> labels(vertexCount);
    std::vector<Eigen::Vector2d> points(vertexCount);
    for (std::size_t v = 0; v < labels_.size(); ++v)
        if (vertexId[v] >= 0)
        {
            labels[static_cast<std::size_t>(vertexId[v])] = labels_[v];
            points[static_cast<std::size_t>(vertexId[v])] = points_[v];
        }
    std::size_t out = 0;
    for (std::size_t f = 0; f < corners_.size(); ++f)
    {
        if (faceId[f] < 0)
            continue;
        for (std::size_t i = 0; i < 3; ++i)
        {
            corners_[out][i] = vertexId[static_cast<std::size_t>(corners_[f][i])];
            neighbors_[out][i] = neighbors_[f][i] < 0 ? -1 : faceId[static_cast<std::size_t>(neighbors_[f][i])];
        }
        ++out;
    }
    corners_.resize(out);
    neighbors_.resize(out);
    labels_ = std::move(labels);
    points_ = std::move(points);
}

bool TriangleSlice::restoreDelaunay()
{
    // Each flip removes an edge for good (Lawson), so at most as many flips as there are vertex pairs; far fewer
    // in practice, where vertices have moved little.
    const std::size_t limit = points_.size() * points_.size();
    std::size_t flips = 0;
    std::vector<std::pair<int, int>> stack;  // (face, i): the edge opposite corner i
    stack.reserve(64);
    // Flips edge (f, i) when it is not locally Delaunay, and stacks the four edges around it for another look.
    const auto repair = [&](int f, int i)
    {
        const int g = neighbors_[static_cast<std::size_t>(f)][static_cast<std::size_t>(i)];
        if (g < 0)
            return true;
        const auto &cf = corners_[static_cast<std::size_t>(f)];
        const int d = corners_[static_cast<std::size_t>(g)][static_cast<std::size_t>(cornerFacing(g, f))];
        if (!inCircle(cf[0], cf[1], cf[2], d))
            return true;
        if (++flips > limit)
            return false;
        flip(f, i);
        stack.emplace_back(f, 0);
        stack.emplace_back(f, 2);
        stack.emplace_back(g, 0);
        stack.emplace_back(g, 1);
        return true;
    };
    // Every edge once (from its lower-numbered face; dead faces have no neighbours), each flip's surroundings again.
    const int faces = faceCount();
    for (int f = 0; f < faces; ++f)
        for (int i = 0; i < 3; ++i)
        {
            if (neighbors_[static_cast<std::size_t>(f)][static_cast<std::size_t>(i)] <= f)
                continue;
            if (!repair(f, i))
                return false;
            while (!stack.empty())
            {
                const auto [g, j] = stack.back();
                stack.pop_back();
                if (!repair(g, j))
                    return false;
            }
        }
    return true;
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

void TriangleSlice::flip(int f, int i)
{
    // f = (a, b, c) counterclockwise with the edge bc opposite a; g = (d, c, b) across it. After the flip,
    // f = (a, b, d) and g = (a, d, c), sharing the edge ad.
    auto &cf = corners_[static_cast<std::size_t>(f)];
    auto &nf = neighbors_[static_cast<std::size_t>(f)];
    const int g = nf[static_cast<std::size_t>(i)];
    auto &cg = corners_[static_cast<std::size_t>(g)];
    auto &ng = neighbors_[static_cast<std::size_t>(g)];
    const int j = cornerFacing(g, f);
    const auto at = [](int k) { return static_cast<std::size_t>(k % 3); };
    const int a = cf[at(i)], b = cf[at(i + 1)], c = cf[at(i + 2)], d = cg[at(j)];
    const int acrossAB = nf[at(i + 2)], acrossCA = nf[at(i + 1)];
    const int acrossBD = ng[at(j + 1)], acrossDC = ng[at(j + 2)];
    cf = {a, b, d};
    nf = {acrossBD, g, acrossAB};
    cg = {a, d, c};
    ng = {acrossDC, acrossCA, f};
    if (!vertexFace_.empty())
    {
        vertexFace_[static_cast<std::size_t>(a)] = f;
        vertexFace_[static_cast<std::size_t>(b)] = f;
        vertexFace_[static_cast<std::size_t>(d)] = f;
        vertexFace_[static_cast<std::size_t>(c)] = g;
    }
    repoint(acrossBD, g, f);
    repoint(acrossCA, f, g);
}

int TriangleSlice::side(int a, int b, const Eigen::Vector2d &p) const
{
    const CGAL::Orientation o = Kernel::Orientation_2()(toPoint(points_[static_cast<std::size_t>(a)]),
                                                        toPoint(points_[static_cast<std::size_t>(b)]), toPoint(p));
    return o == CGAL::LEFT_TURN ? 1 : (o == CGAL::RIGHT_TURN ? -1 : 0);
}

int TriangleSlice::cornerFacing(int g, int f) const
{
    const auto &n = neighbors_[static_cast<std::size_t>(g)];
    return n[0] == f ? 0 : (n[1] == f ? 1 : 2);
}

void TriangleSlice::repoint(int face, int from, int to)
{
    if (face < 0)
        return;
    for (auto &n : neighbors_[static_cast<std::size_t>(face)])
        if (n == from)
            n = to;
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
