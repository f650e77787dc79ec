#include "stplan/world/MovingObstacleGrid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace stplan::world
{
namespace
{
/** The side of a grid cell, m, unless the grid would have more than MAX_CELLS_PER_AXIS cells a side. */
constexpr double CELL_SIDE = 2.0;
constexpr int MAX_CELLS_PER_AXIS = 128;
/** How much the swept boxes are padded beyond the radius, m, plus a relative part: far more than any rounding. */
constexpr double PAD = 1e-6;

/** A disc's swept box in one bucket, padded; empty (lower above upper) in a bucket before its sample time. */
struct SweptBox
{
    Eigen::Vector2d lower{Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity())};
    Eigen::Vector2d upper{Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity())};

    bool empty() const { return lower.x() > upper.x(); }
};

/** The box a constant-velocity track sweeps over [from, to] (times past its sample time), padded by its radius. */
SweptBox sweptBox(const ObstacleTrack &track, double from, double to)
{
    const Eigen::Vector2d &p = track.positions()[0];
    const Eigen::Vector2d &v = track.tailVelocity();
    const Eigen::Vector2d a = p + v * from;
    const Eigen::Vector2d b = p + v * to;
    const double reach =
        track.radius() + PAD * (1.0 + p.cwiseAbs().sum() + v.cwiseAbs().sum() * std::max(std::abs(from), std::abs(to)));
    return {a.cwiseMin(b) - Eigen::Vector2d::Constant(reach), a.cwiseMax(b) + Eigen::Vector2d::Constant(reach)};
}

bool isConstantVelocity(const ObstacleTrack &track)
{
    return track.sampleCount() == 1 && track.hasTail() && std::isfinite(track.times()[0]) &&
           track.positions()[0].allFinite() && track.tailVelocity().allFinite();
}

/** Every indexed disc's box in every bucket it is present in (the bucket's part after its sample time), bucket
    by bucket, and the corners of the box around them all (infinite if there is none or it is beyond doubles). */
std::vector<SweptBox> bucketBoxes(const std::vector<ObstacleTrack> &tracks, const std::vector<std::uint32_t> &indexed,
                                  double origin, Eigen::Vector2d *lowerCorner, Eigen::Vector2d *upperCorner)
{
    constexpr int BUCKETS = MovingObstacleGrid::BUCKETS;
    constexpr double BUCKET_SECONDS = MovingObstacleGrid::BUCKET_SECONDS;
    std::vector<SweptBox> boxes(indexed.size() * BUCKETS);
    Eigen::Vector2d lower = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d upper = -lower;
    for (int b = 0; b < BUCKETS; ++b)
        for (std::size_t k = 0; k < indexed.size(); ++k)
        {
            const ObstacleTrack &track = tracks[indexed[k]];
            const double sampleTime = track.times()[0];
            const double bucketEnd = origin + (b + 1) * BUCKET_SECONDS;
            if (bucketEnd < sampleTime)
                continue;
            const double bucketBegin = std::max(origin + b * BUCKET_SECONDS, sampleTime);
            const std::size_t slot = static_cast<std::size_t>(b) * indexed.size() + k;
            boxes[slot] = sweptBox(track, bucketBegin - sampleTime, bucketEnd - sampleTime);
            lower = lower.cwiseMin(boxes[slot].lower);
            upper = upper.cwiseMax(boxes[slot].upper);
        }
    *lowerCorner = lower;
    *upperCorner = upper;
    return boxes;
}

/** How many (cell, box) entries the non-empty boxes make; boxCells(box, &c0, &c1, &r0, &r1) gives a box's cells. */
template <class BoxCells>
std::size_t countEntries(const std::vector<SweptBox> &boxes, const BoxCells &boxCells)
{
    std::size_t entryCount = 0;
    for (const SweptBox &box : boxes)
    {
        if (box.empty())
            continue;
        int c0 = 0, c1 = 0, r0 = 0, r1 = 0;
        boxCells(box, &c0, &c1, &r0, &r1);
        entryCount += static_cast<std::size_t>(c1 - c0 + 1) * static_cast<std::size_t>(r1 - r0 + 1);
    }
    return entryCount;
}

/** visit(cell, track) for each cell of each non-empty box (bucket by bucket, as bucketBoxes made them), cells
    numbered bucket, row, column. */
template <class BoxCells, class Visit>
void forEachEntry(const std::vector<SweptBox> &boxes, const std::vector<std::uint32_t> &indexed, int columns,
                  std::size_t cellsPerBucket, const BoxCells &boxCells, Visit &&visit)
{
    for (int b = 0; b < MovingObstacleGrid::BUCKETS; ++b)
        for (std::size_t k = 0; k < indexed.size(); ++k)
        {
            const SweptBox &box = boxes[static_cast<std::size_t>(b) * indexed.size() + k];
            if (box.empty())
                continue;
            int c0 = 0, c1 = 0, r0 = 0, r1 = 0;
            boxCells(box, &c0, &c1, &r0, &r1);
            for (int r = r0; r <= r1; ++r)
                for (int c = c0; c <= c1; ++c)
                    visit(static_cast<std::size_t>(b) * cellsPerBucket +
                              static_cast<std::size_t>(r) * static_cast<std::size_t>(columns) +
                              static_cast<std::size_t>(c),
                          indexed[k]);
        }
}
}  // namespace

MovingObstacleGrid::MovingObstacleGrid(const MovingObstacles &obstacles, std::size_t maxEntries)
{
    const auto &tracks = obstacles.tracks();
    std::vector<std::uint32_t> indexed;
    for (std::size_t i = 0; i < tracks.size(); ++i)
        (isConstantVelocity(tracks[i]) ? indexed : unindexed_).push_back(static_cast<std::uint32_t>(i));
    if (indexed.empty())
        return;
    origin_ = std::numeric_limits<double>::infinity();
    for (const std::uint32_t i : indexed)
        origin_ = std::min(origin_, tracks[i].times()[0]);

    Eigen::Vector2d lower;
    Eigen::Vector2d upper;
    const std::vector<SweptBox> boxes = bucketBoxes(tracks, indexed, origin_, &lower, &upper);
    const auto leaveEveryTrackToThePlainScan = [&]
    {
        unindexed_.insert(unindexed_.end(), indexed.begin(), indexed.end());
        std::sort(unindexed_.begin(), unindexed_.end());
    };
    if (!lower.allFinite() || !upper.allFinite())
    {
        // Boxes beyond any double grid: leave every track to the plain scan.
        leaveEveryTrackToThePlainScan();
        return;
    }
    lower_ = lower;
    const double extent = (upper - lower).maxCoeff();
    cell_ = std::max(CELL_SIDE, extent / MAX_CELLS_PER_AXIS);
    inverseCell_ = 1.0 / cell_;
    columns_ = std::min(MAX_CELLS_PER_AXIS, std::max(1, static_cast<int>(std::ceil((upper.x() - lower.x()) / cell_))));
    rows_ = std::min(MAX_CELLS_PER_AXIS, std::max(1, static_cast<int>(std::ceil((upper.y() - lower.y()) / cell_))));

    // Compressed rows: count the entries of each cell, then fill them in.
    const std::size_t cellsPerBucket = static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_);
    const auto boxCells = [this](const SweptBox &box, int *c0, int *c1, int *r0, int *r1)
    {
        cellRange(box.lower.x(), box.upper.x(), lower_.x(), columns_, c0, c1);
        cellRange(box.lower.y(), box.upper.y(), lower_.y(), rows_, r0, r1);
    };
    // Count the entries from each box's cell ranges before allocating any: many large discs close together enter
    // nearly every cell of every bucket, and beyond maxEntries the plain scan is the cheaper answer.
    if (countEntries(boxes, boxCells) > maxEntries)
    {
        leaveEveryTrackToThePlainScan();
        return;
    }
    cellBegin_.assign(cellsPerBucket * BUCKETS + 1, 0);
    forEachEntry(boxes, indexed, columns_, cellsPerBucket, boxCells,
                 [&](std::size_t cell, std::uint32_t) { ++cellBegin_[cell + 1]; });
    for (std::size_t c = 1; c < cellBegin_.size(); ++c)
        cellBegin_[c] += cellBegin_[c - 1];
    entries_.resize(cellBegin_.back());
    std::vector<std::uint32_t> fill(cellBegin_.begin(), cellBegin_.end() - 1);
    forEachEntry(boxes, indexed, columns_, cellsPerBucket, boxCells,
                 [&](std::size_t cell, std::uint32_t track) { entries_[fill[cell]++] = track; });
}

void MovingObstacleGrid::cellRange(double lower, double upper, double origin, int count, int *first, int *last) const
{
    // Clamping keeps the map from coordinates to cells monotone (and it is the same map for the discs' boxes and
    // the motions'), so overlapping intervals share a cell.
    const auto clampCell = [&](double x)
    {
        const double c = (x - origin) * inverseCell_;
        return c < 1.0 ? 0 : (c >= count ? count - 1 : static_cast<int>(c));
    };
    *first = clampCell(lower);
    *last = clampCell(upper);
}

bool MovingObstacleGrid::isMotionClear(const MovingObstacles &obstacles, const Eigen::Vector2d &p0, double t0,
                                       const Eigen::Vector2d &p1, double t1, std::size_t *hint) const
{
    const double first = std::floor((t0 - origin_) / BUCKET_SECONDS);
    const double last = std::floor((t1 - origin_) / BUCKET_SECONDS);
    if (entries_.empty() || !(first >= 0.0) || !(last < BUCKETS) || !(t1 >= t0) || !p0.allFinite() || !p1.allFinite())
        return obstacles.isMotionClear(p0, t0, p1, t1, hint);
    const std::size_t count = obstacles.size();
    const std::size_t hinted = *hint;
    if (hinted < count && !obstacles.isMotionClearOf(hinted, p0, t0, p1, t1))
        return false;
    const auto blocks = [&](std::size_t i)
    {
        if (i == hinted || obstacles.isMotionClearOf(i, p0, t0, p1, t1))
            return false;
        *hint = i;
        return true;
    };
    for (const std::uint32_t i : unindexed_)
        if (blocks(i))
            return false;
    // The robot's motion lies in the box of its end points.
    int c0 = 0, c1 = 0, r0 = 0, r1 = 0;
    cellRange(std::min(p0.x(), p1.x()), std::max(p0.x(), p1.x()), lower_.x(), columns_, &c0, &c1);
    cellRange(std::min(p0.y(), p1.y()), std::max(p0.y(), p1.y()), lower_.y(), rows_, &r0, &r1);
    const std::size_t cellsPerBucket = static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_);
    // A disc in several of these cells is tested once: the ones tested so far, while they are few.
    std::array<std::uint32_t, 32> tested{};
    std::size_t testedCount = 0;
    for (auto b = static_cast<std::size_t>(first); b <= static_cast<std::size_t>(last); ++b)
        for (int r = r0; r <= r1; ++r)
            for (int c = c0; c <= c1; ++c)
            {
                const std::size_t cell = b * cellsPerBucket + static_cast<std::size_t>(r) * columns_ + c;
                for (std::uint32_t e = cellBegin_[cell]; e < cellBegin_[cell + 1]; ++e)
                {
                    const std::uint32_t i = entries_[e];
                    if (std::find(tested.begin(), tested.begin() + static_cast<std::ptrdiff_t>(testedCount), i) !=
                        tested.begin() + static_cast<std::ptrdiff_t>(testedCount))
                        continue;
                    if (testedCount < tested.size())
                        tested[testedCount++] = i;
                    if (blocks(i))
                        return false;
                }
            }
    return true;
}
}  // namespace stplan::world
