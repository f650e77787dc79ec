// The timed triangle graph of the front end and of DC (planners/src/frontend/TimedTriangleGraph.h, a private header):
// its slices cover the workspace, their faces know their neighbours, and slices are built on first use and cached.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "CgalTypes.h"
#include "common/PlannerFixtures.h"
#include "common/RandomObstacles.h"
#include "frontend/TimedTriangleGraph.h"

using stplan::planners::detail::Kernel;
using stplan::planners::detail::Point;
using stplan::planners::detail::TimedTriangleGraph;
using stplan::planners::detail::TriangleSlice;
namespace world = stplan::world;

namespace
{
/** Twice the signed area of the triangle (a, b, c). */
double cross(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c)
{
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

/** Brute force: whether p lies in face f of the slice (border included, up to a relative tolerance). */
bool faceContains(const TriangleSlice &slice, int f, const Eigen::Vector2d &p)
{
    const Eigen::Vector2d &a = slice.vertexPosition(f, 0);
    const Eigen::Vector2d &b = slice.vertexPosition(f, 1);
    const Eigen::Vector2d &c = slice.vertexPosition(f, 2);
    const double area = cross(a, b, c);
    const double sign = area > 0.0 ? 1.0 : -1.0;
    const double tolerance = -1e-9 * std::abs(area);
    return sign * cross(a, b, p) >= tolerance && sign * cross(b, c, p) >= tolerance &&
           sign * cross(c, a, p) >= tolerance;
}

/** Brute force: the faces whose interior holds p with a margin (none when p is near an edge). */
std::vector<int> facesStrictlyContaining(const TriangleSlice &slice, const Eigen::Vector2d &p, double margin)
{
    std::vector<int> faces;
    for (int f = 0; f < slice.faceCount(); ++f)
    {
        const Eigen::Vector2d &a = slice.vertexPosition(f, 0);
        const Eigen::Vector2d &b = slice.vertexPosition(f, 1);
        const Eigen::Vector2d &c = slice.vertexPosition(f, 2);
        const double sign = cross(a, b, c) > 0.0 ? 1.0 : -1.0;
        // Distances from p to the three edge lines, positive inside.
        const double da = sign * cross(a, b, p) / (b - a).norm();
        const double db = sign * cross(b, c, p) / (c - b).norm();
        const double dc = sign * cross(c, a, p) / (a - c).norm();
        if (da > margin && db > margin && dc > margin)
            faces.push_back(f);
    }
    return faces;
}

double totalArea(const TriangleSlice &slice)
{
    double area = 0.0;
    for (int f = 0; f < slice.faceCount(); ++f)
        area +=
            0.5 * std::abs(cross(slice.vertexPosition(f, 0), slice.vertexPosition(f, 1), slice.vertexPosition(f, 2)));
    return area;
}

world::MovingObstacles crowd(unsigned seed, int count)
{
    std::mt19937_64 engine(seed);
    return stplan::test::randomObstacles(engine, count, 0.3);
}
}  // namespace

TEST(TimedTriangleGraph, EveryAdmissiblePositionLiesInAFaceThatContainsIt)
{
    const world::MovingObstacles obstacles = crowd(11, 25);
    for (const world::WorkspaceBoundary &boundary : {world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}),
                                                     world::WorkspaceBoundary::circle({5.0, 5.0}, 5.0)})
    {
        TimedTriangleGraph graph(obstacles, boundary, 0.0, 0.5, 8);
        for (int k = 0; k < graph.sliceCount(); ++k)
        {
            const TriangleSlice &slice = graph.slice(k);
            ASSERT_GT(slice.faceCount(), 0);
            for (int i = 0; i <= 40; ++i)
                for (int j = 0; j <= 40; ++j)
                {
                    const Eigen::Vector2d p(0.25 * i, 0.25 * j);
                    if (!boundary.contains(p))
                        continue;
                    const int face = slice.locate(p);
                    ASSERT_GE(face, 0) << boundary.describe() << " slice " << k << " at " << p.transpose();
                    EXPECT_TRUE(faceContains(slice, face, p)) << "slice " << k << " at " << p.transpose();
                }
        }
    }
}

TEST(TimedTriangleGraph, FacesTileTheBoundaryPolygon)
{
    const world::MovingObstacles obstacles = crowd(12, 30);
    const auto rectangle = world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0});
    TimedTriangleGraph square(obstacles, rectangle, 0.0, 1.0, 4);
    ASSERT_EQ(square.boundaryVertices().size(), 4u);
    const Eigen::Vector2d extent = square.boundaryVertices()[2] - square.boundaryVertices()[0];
    EXPECT_GT(extent.x(), 10.0);  // the hull stands outside the workspace
    for (int k = 0; k < square.sliceCount(); ++k)
        EXPECT_NEAR(totalArea(square.slice(k)), extent.x() * extent.y(), 1e-9) << k;

    TimedTriangleGraph disc(obstacles, world::WorkspaceBoundary::circle({5.0, 5.0}, 5.0), 0.0, 1.0, 4);
    const auto &vertices = disc.boundaryVertices();
    double polygonArea = 0.0;
    for (std::size_t i = 0; i < vertices.size(); ++i)
        polygonArea += 0.5 * cross(Eigen::Vector2d(5.0, 5.0), vertices[i], vertices[(i + 1) % vertices.size()]);
    for (int k = 0; k < disc.sliceCount(); ++k)
        EXPECT_NEAR(totalArea(disc.slice(k)), polygonArea, 1e-9) << k;
}

TEST(TimedTriangleGraph, LocatedFaceMatchesABruteForcePointInTriangleTest)
{
    const world::MovingObstacles obstacles = crowd(13, 20);
    TimedTriangleGraph graph(obstacles, world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}), 0.0, 0.5, 6);
    std::mt19937_64 engine(14);
    std::uniform_real_distribution<double> coordinate(0.0, 10.0);
    int compared = 0;
    for (int k = 0; k < graph.sliceCount(); ++k)
    {
        const TriangleSlice &slice = graph.slice(k);
        for (int sample = 0; sample < 300; ++sample)
        {
            const Eigen::Vector2d p(coordinate(engine), coordinate(engine));
            const std::vector<int> faces = facesStrictlyContaining(slice, p, 1e-6);
            if (faces.empty())
                continue;  // on or next to an edge: either face is right
            ASSERT_EQ(faces.size(), 1u) << "faces overlap at " << p.transpose();
            EXPECT_EQ(slice.locate(p), faces.front()) << p.transpose();
            // A hint does not change the answer.
            EXPECT_EQ(slice.locate(p, slice.faceCount() - 1), faces.front()) << p.transpose();
            ++compared;
        }
    }
    EXPECT_GT(compared, 1500);
}

TEST(TimedTriangleGraph, FacesAcrossEdgesShareThoseEdgesAndPointBack)
{
    const world::MovingObstacles obstacles = crowd(15, 20);
    TimedTriangleGraph graph(obstacles, world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}), 0.0, 0.5, 3);
    for (int k = 0; k < graph.sliceCount(); ++k)
    {
        const TriangleSlice &slice = graph.slice(k);
        int interiorEdges = 0;
        for (int f = 0; f < slice.faceCount(); ++f)
            for (int i = 0; i < 3; ++i)
            {
                const Eigen::Vector2d &a = slice.vertexPosition(f, (i + 1) % 3);
                const Eigen::Vector2d &b = slice.vertexPosition(f, (i + 2) % 3);
                EXPECT_NEAR(slice.gateWidth(f, i), (b - a).norm(), 1e-12);
                const int neighbor = slice.neighbors(f)[i];
                if (neighbor < 0)
                {
                    // Only the hull, the boundary polygon, has no face behind it.
                    EXPECT_LT(slice.vertices(f)[(i + 1) % 3], 0);
                    EXPECT_LT(slice.vertices(f)[(i + 2) % 3], 0);
                    continue;
                }
                ++interiorEdges;
                // The neighbour has both ends of the edge and lists f across it.
                std::set<int> shared;
                int across = -1;
                for (int j = 0; j < 3; ++j)
                {
                    const Eigen::Vector2d &v = slice.vertexPosition(neighbor, j);
                    if (v == a || v == b)
                        shared.insert(j);
                    else
                        across = j;
                }
                ASSERT_EQ(shared.size(), 2u) << "slice " << k << " face " << f << " edge " << i;
                ASSERT_GE(across, 0);
                EXPECT_EQ(slice.neighbors(neighbor)[across], f);
                // A point just across the edge's middle lies in the neighbour.
                const Eigen::Vector2d middle = 0.5 * (a + b);
                const Eigen::Vector2d away = (middle - slice.vertexPosition(f, i)).normalized();
                const Eigen::Vector2d beyond = middle + 1e-7 * away;
                EXPECT_TRUE(faceContains(slice, neighbor, beyond)) << "slice " << k << " face " << f;
            }
        EXPECT_GT(interiorEdges, 0);
    }
}

TEST(TimedTriangleGraph, SlicesAreBuiltOnFirstUseAtTheirOwnTimeAndCached)
{
    world::MovingObstacles obstacles;
    world::ObstacleTrack walker(7, 0.3);
    walker.addSample(1.0, {2.0, 5.0});
    walker.setTailVelocity({1.0, 0.0});
    obstacles.add(walker);
    world::ObstacleTrack late(8, 0.3);  // appears at 2.5 s
    late.addSample(2.5, {8.0, 8.0});
    late.setTailVelocity({0.0, 0.0});
    obstacles.add(late);
    obstacles.add(stplan::test::movingDisc(9, {20.0, 20.0}, {0.0, 0.0}));  // beyond the hull: never a vertex

    TimedTriangleGraph graph(obstacles, world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}), 1.0, 0.5, 7);
    EXPECT_EQ(graph.sliceCount(), 7);
    EXPECT_DOUBLE_EQ(graph.sliceTime(4), 3.0);
    EXPECT_EQ(graph.sliceAt(1.0 + 1.26), 3);  // nearest slice
    EXPECT_EQ(graph.sliceAt(-5.0), 0);        // clamped
    EXPECT_EQ(graph.sliceAt(100.0), 6);

    // Built out of order: slice 4 (t = 3 s) first, then slice 0 (t = 1 s).
    const TriangleSlice &later = graph.slice(4);
    const TriangleSlice &first = graph.slice(0);
    EXPECT_EQ(&graph.slice(4), &later);  // cached, not rebuilt
    EXPECT_EQ(&graph.slice(0), &first);
    const auto obstacleVertices = [](const TriangleSlice &slice)
    {
        std::set<std::pair<int, std::pair<double, double>>> found;
        for (int f = 0; f < slice.faceCount(); ++f)
            for (int i = 0; i < 3; ++i)
                if (slice.vertices(f)[i] >= 0)
                    found.insert(
                        {slice.vertices(f)[i], {slice.vertexPosition(f, i).x(), slice.vertexPosition(f, i).y()}});
        return found;
    };
    // Labels are indices into the prediction; positions are the predictions at the slice's time.
    using Vertex = std::pair<int, std::pair<double, double>>;
    EXPECT_EQ(obstacleVertices(first), (std::set<Vertex>{{0, {2.0, 5.0}}}));
    EXPECT_EQ(obstacleVertices(later), (std::set<Vertex>{{0, {4.0, 5.0}}, {1, {8.0, 8.0}}}));
}

TEST(TimedTriangleGraph, ContainsAtMovesAFaceToAnotherSlice)
{
    world::MovingObstacles obstacles;
    for (int i = 0; i < 3; ++i)
        obstacles.add(stplan::test::movingDisc(i, Eigen::Vector2d(3.0 + 2.0 * i, i == 1 ? 7.0 : 3.0), {1.0, 0.0}));
    TimedTriangleGraph graph(obstacles, world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0}), 0.0, 0.5, 5);
    const TriangleSlice &slice = graph.slice(0);
    // The face spanned by the three obstacles: (3, 3), (5, 7), (7, 3) at t = 0, shifted by 2 m at t = 2 s.
    const int face = slice.locate({5.0, 4.0});
    ASSERT_GE(face, 0);
    std::set<int> labels(slice.vertices(face).begin(), slice.vertices(face).end());
    ASSERT_EQ(labels, (std::set<int>{0, 1, 2}));
    EXPECT_TRUE(graph.containsAt(slice.vertices(face), 0, {5.0, 4.0}));
    EXPECT_FALSE(graph.containsAt(slice.vertices(face), 4, {5.0, 4.0}));  // the face has moved past it
    EXPECT_TRUE(graph.containsAt(slice.vertices(face), 4, {7.0, 4.0}));
    EXPECT_TRUE(graph.containsAt(slice.vertices(face), 4, {5.0, 3.0}));  // on its border
    EXPECT_FALSE(graph.containsAt(slice.vertices(face), 4, {5.0, 2.9}));
}

namespace
{
/** The faces of a slice as their vertex labels in the order the slice lists them, each with the label triples of
    its neighbours across its three edges (empty for none). */
using FaceRecord = std::pair<TriangleSlice::Triple, std::array<TriangleSlice::Triple, 3>>;
std::set<FaceRecord> labelTriples(const TriangleSlice &slice)
{
    std::set<FaceRecord> faces;
    for (int f = 0; f < slice.faceCount(); ++f)
    {
        FaceRecord record{slice.vertices(f), {}};
        for (int i = 0; i < 3; ++i)
        {
            const int neighbor = slice.neighbors(f)[i];
            record.second[static_cast<std::size_t>(i)] =
                neighbor < 0 ? TriangleSlice::Triple{0, 0, 0} : slice.vertices(neighbor);
        }
        faces.insert(record);
    }
    return faces;
}

/** Brute force: the number of (face, vertex) pairs of the slice with the vertex strictly inside the face's
    circumcircle (0 for a Delaunay triangulation), up to a relative tolerance. */
int emptyCircleViolations(const TriangleSlice &slice)
{
    std::vector<Eigen::Vector2d> points;
    for (int f = 0; f < slice.faceCount(); ++f)
        for (int i = 0; i < 3; ++i)
            points.push_back(slice.vertexPosition(f, i));
    int violations = 0;
    for (int f = 0; f < slice.faceCount(); ++f)
    {
        const Eigen::Vector2d &a = slice.vertexPosition(f, 0);
        const Eigen::Vector2d &b = slice.vertexPosition(f, 1);
        const Eigen::Vector2d &c = slice.vertexPosition(f, 2);
        const double d = 2.0 * cross(a, b, c);
        const Eigen::Vector2d center((a.squaredNorm() * (b.y() - c.y()) + b.squaredNorm() * (c.y() - a.y()) +
                                      c.squaredNorm() * (a.y() - b.y())) /
                                         d,
                                     (a.squaredNorm() * (c.x() - b.x()) + b.squaredNorm() * (a.x() - c.x()) +
                                      c.squaredNorm() * (b.x() - a.x())) /
                                         d);
        const double radius = (a - center).norm();
        for (const auto &p : points)
            if ((p - center).norm() < radius * (1.0 - 1e-9))
                ++violations;
    }
    return violations;
}
}  // namespace

TEST(TimedTriangleGraph, SlicesMovedFromTheirNeighboursEqualFreshTriangulations)
{
    // Slices built in order are moved from the one before (obstacles removed, moved, inserted, edges flipped); each
    // must be the Delaunay triangulation a graph that builds only that slice gets from CGAL, every face listing its
    // corners and neighbours in the same order. Short and long steps
    // between slices, so that some moves invert faces.
    int slices = 0;
    int moved = 0;
    int flippedSomewhere = 0;
    for (unsigned seed = 21; seed < 27; ++seed)
        for (const double dt : {0.1, 0.5})
        {
            const world::MovingObstacles obstacles = crowd(seed, 40);
            const auto boundary = seed % 2 == 0 ? world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0})
                                                : world::WorkspaceBoundary::circle({5.0, 5.0}, 5.0);
            TimedTriangleGraph inOrder(obstacles, boundary, 0.0, dt, 12);
            std::set<FaceRecord> previous;
            for (int k = 0; k < inOrder.sliceCount(); ++k)
            {
                TimedTriangleGraph alone(obstacles, boundary, 0.0, dt, 12);
                const TriangleSlice &moved = inOrder.slice(k);
                const auto triples = labelTriples(moved);
                EXPECT_EQ(triples, labelTriples(alone.slice(k))) << "seed " << seed << " dt " << dt << " slice " << k;
                EXPECT_EQ(emptyCircleViolations(moved), 0) << "seed " << seed << " dt " << dt << " slice " << k;
                EXPECT_NEAR(totalArea(moved), totalArea(alone.slice(k)), 1e-9);
                if (k > 0 && triples != previous)
                    ++flippedSomewhere;
                previous = triples;
                ++slices;
            }
            moved += inOrder.movedSliceCount();
        }
    EXPECT_EQ(slices, 6 * 2 * 12);
    EXPECT_GT(flippedSomewhere, 20);  // the structure did change between slices
    // Every graph's first slice is triangulated anew; nearly all the others are moved, through obstacles that
    // appear, jump and leave the hull and faces that invert between slices.
    EXPECT_GE(moved, (slices - 12) * 95 / 100);
    EXPECT_LE(moved, slices - 12);
}

TEST(TimedTriangleGraph, WalkingLocateFindsTheFaceFromAnyHint)
{
    const world::MovingObstacles obstacles = crowd(31, 60);
    TimedTriangleGraph graph(obstacles, world::WorkspaceBoundary::circle({5.0, 5.0}, 5.0), 0.0, 0.1, 20);
    std::mt19937_64 engine(32);
    std::uniform_real_distribution<double> coordinate(-1.0, 11.0);
    int located = 0;
    int outside = 0;
    for (int k = 0; k < graph.sliceCount(); ++k)
    {
        const TriangleSlice &slice = graph.slice(k);
        for (int sample = 0; sample < 200; ++sample)
        {
            const Eigen::Vector2d p(coordinate(engine), coordinate(engine));
            const int hint = static_cast<int>(engine() % static_cast<unsigned>(slice.faceCount()));
            const int face = slice.locate(p, hint);
            bool inAny = false;
            for (int f = 0; f < slice.faceCount() && !inAny; ++f)
                inAny = faceContains(slice, f, p);
            if (face < 0)
            {
                EXPECT_FALSE(inAny) << p.transpose();
                ++outside;
                continue;
            }
            EXPECT_TRUE(faceContains(slice, face, p)) << "slice " << k << " at " << p.transpose();
            ++located;
        }
    }
    EXPECT_GT(located, 2000);
    EXPECT_GT(outside, 50);
}

TEST(TimedTriangleGraph, MovedSlicesOfCocircularVerticesAreDelaunayByTheExactPredicate)
{
    // A lattice of obstacles that moves as one, so that every slice is full of four vertices on one circle (exactly
    // at t = 0, within rounding later): the repairs' in-circle test cannot decide these in floating point and must
    // leave them to the exact predicate. No vertex may lie strictly inside any face's circumcircle.
    const auto boundary = world::WorkspaceBoundary::rectangle({0.0, 0.0}, {10.0, 10.0});
    const double pi = std::acos(-1.0);
    for (int scene = 0; scene < 4; ++scene)
    {
        world::MovingObstacles obstacles;
        const Eigen::Vector2d velocity = scene % 2 == 0 ? Eigen::Vector2d(0.25, 0.125) : Eigen::Vector2d(-0.3, 0.7);
        int id = 0;
        if (scene < 2)
            for (int i = 0; i < 6; ++i)
                for (int j = 0; j < 6; ++j, ++id)
                    obstacles.add(stplan::test::movingDisc(id, {2.0 + 1.25 * i, 2.0 + 1.25 * j}, velocity));
        else
            for (; id < 40; ++id)  // on one circle, up to the rounding of their coordinates
                obstacles.add(stplan::test::movingDisc(
                    id,
                    Eigen::Vector2d(5.0, 5.0) +
                        3.0 * Eigen::Vector2d(std::cos(0.05 * pi * id), std::sin(0.05 * pi * id)),
                    velocity));
        TimedTriangleGraph graph(obstacles, boundary, 0.0, 0.1, 12);
        std::vector<Point> points;
        int checked = 0;
        for (int k = 0; k < graph.sliceCount(); ++k)
        {
            const TriangleSlice &slice = graph.slice(k);
            points.clear();
            for (int f = 0; f < slice.faceCount(); ++f)
                for (int i = 0; i < 3; ++i)
                    points.emplace_back(slice.vertexPosition(f, i).x(), slice.vertexPosition(f, i).y());
            for (int f = 0; f < slice.faceCount(); ++f)
            {
                const Point a(slice.vertexPosition(f, 0).x(), slice.vertexPosition(f, 0).y());
                const Point b(slice.vertexPosition(f, 1).x(), slice.vertexPosition(f, 1).y());
                const Point c(slice.vertexPosition(f, 2).x(), slice.vertexPosition(f, 2).y());
                for (const Point &p : points)
                    ASSERT_NE(Kernel::Side_of_oriented_circle_2()(a, b, c, p), CGAL::ON_POSITIVE_SIDE)
                        << "slice " << k << " face " << f;
                ++checked;
            }
        }
        EXPECT_EQ(graph.movedSliceCount(), graph.sliceCount() - 1);  // every slice after the first was repaired
        EXPECT_GT(checked, 12 * 40);
    }
}
