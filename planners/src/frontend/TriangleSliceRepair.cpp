// TriangleSlice's Delaunay repair: the edge flips, vertex removal and insertion, and Lawson's flips.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "frontend/TriangleSlice.h"

namespace stplan::planners::detail
{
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
}  // namespace stplan::planners::detail
