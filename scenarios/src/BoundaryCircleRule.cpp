#include "BoundaryCircleRule.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <utility>

#include "Text.h"
#include "stplan/world/Exception.h"

namespace stplan::scenarios::detail
{
namespace
{
/** The rule's thresholds (docs/SEQUENCES.md): at least WALKED_BY distinct pedestrians pass within WALKED_WITHIN of a
    start or goal, and one is within the safe distance of it in at most BUSY_SHARE of the frames; the radius is a
    multiple of RADIUS_STEP. */
constexpr int WALKED_BY = 10;
constexpr double WALKED_WITHIN = 0.5;
constexpr double BUSY_SHARE = 0.2;
constexpr double RADIUS_STEP = 0.1;

/** The start lies at centre - (R, 0), the goal at centre + (R, 0). */
constexpr int START_SIDE = -1;
constexpr int GOAL_SIDE = 1;

/** Radius indices lo..hi (radius k x RADIUS_STEP), inclusive. */
struct IndexRange
{
    long long lo;
    long long hi;
};

/** Indices lo..hi are covered by `count` distinct keys (pedestrians or frames). */
struct CountPiece
{
    long long lo;
    long long hi;
    long long count;
};

/** One resampled sample: where, in which frame, of which pedestrian. */
struct Sample
{
    Eigen::Vector2d position;
    long long frame;
    int id;
};

/** Whether the start (side -1: centre - (R, 0)) or goal (side +1: centre + (R, 0)) of radius R = k x RADIUS_STEP
    lies closer than `within` to p: |p - point| < within, computed as Eigen's norm computes it. */
bool covers(const Eigen::Vector2d &p, const Eigen::Vector2d &center, int side, double within, long long k)
{
    const double radius = static_cast<double>(k) * RADIUS_STEP;
    const double dx = p.x() - (side == START_SIDE ? center.x() - radius : center.x() + radius);
    const double dy = p.y() - center.y();
    return std::sqrt(dx * dx + dy * dy) < within;
}

/** The indices in [1, kMax] whose point on the side lies closer than `within` to p: contiguous, as a disc meets a
    line in a segment. The segment's ends are computed, then settled by the exact test on the few indices around
    each end, so that the answer is the test's on every index and the cost does not depend on within / RADIUS_STEP. */
std::optional<IndexRange> coveredIndices(const Eigen::Vector2d &p, const Eigen::Vector2d &center, int side,
                                         double within, long long kMax)
{
    const double dy = std::abs(p.y() - center.y());
    if (dy >= within + 1e-9)
        return std::nullopt;
    const double along = side * (p.x() - center.x());
    const double halfChord = std::sqrt(std::max(0.0, within * within - dy * dy));
    const double lo = std::floor((along - halfChord) / RADIUS_STEP) - 1.0;
    const double hi = std::ceil((along + halfChord) / RADIUS_STEP) + 1.0;
    if (hi < 1.0 || lo > static_cast<double>(kMax))
        return std::nullopt;
    long long from = lo < 1.0 ? 1 : static_cast<long long>(lo);
    long long to = std::min(kMax, static_cast<long long>(hi));
    while (from <= to && !covers(p, center, side, within, from))
        ++from;
    while (to >= from && !covers(p, center, side, within, to))
        --to;
    if (from > to)
        return std::nullopt;
    return IndexRange{from, to};
}

using Cover = std::pair<long long, IndexRange>;

/** Puts (key, range) pairs in increasing key order, keeping the order within a key: a pass when they come grouped
    by increasing key (a pedestrian's samples), a counting sort when the keys span few values per pair (frames),
    a sort otherwise. */
void groupByKey(std::vector<Cover> &covers)
{
    if (std::is_sorted(covers.begin(), covers.end(), [](const Cover &a, const Cover &b) { return a.first < b.first; }))
        return;
    const auto [lowest, highest] = std::minmax_element(covers.begin(), covers.end(),
                                                       [](const Cover &a, const Cover &b) { return a.first < b.first; });
    const long long low = lowest->first;
    const double span = static_cast<double>(highest->first) - static_cast<double>(low) + 1.0;
    if (span > 4.0 * static_cast<double>(covers.size()) + 1024.0)
    {
        std::stable_sort(covers.begin(), covers.end(), [](const Cover &a, const Cover &b) { return a.first < b.first; });
        return;
    }
    std::vector<std::size_t> begin(static_cast<std::size_t>(span) + 1, 0);
    for (const Cover &c : covers)
        ++begin[static_cast<std::size_t>(c.first - low) + 1];
    for (std::size_t i = 1; i < begin.size(); ++i)
        begin[i] += begin[i - 1];
    std::vector<Cover> grouped(covers.size());
    for (const Cover &c : covers)
        grouped[begin[static_cast<std::size_t>(c.first - low)]++] = c;
    covers.swap(grouped);
}

/** Sorts (key, range) pairs by key, then by the range's start: grouped by key first (groupByKey), then each group
    sorted, or reversed when in decreasing order (a pedestrian walking the other way). */
void sortByKeyAndStart(std::vector<Cover> &covers)
{
    const auto byStart = [](const Cover &a, const Cover &b) { return a.second.lo < b.second.lo; };
    groupByKey(covers);
    for (auto group = covers.begin(); group != covers.end();)
    {
        const auto end = std::find_if(group, covers.end(), [&](const Cover &c) { return c.first != group->first; });
        if (std::is_sorted(group, end, [&](const Cover &a, const Cover &b) { return byStart(b, a); }))
            std::reverse(group, end);
        else if (!std::is_sorted(group, end, byStart))
            std::sort(group, end, byStart);
        group = end;
    }
}

/** The pieces of positive count of the number of runs covering each index, from the runs' first indices and the
    indices after their last (both sorted). */
std::vector<CountPiece> coverPieces(const std::vector<long long> &starts, const std::vector<long long> &ends)
{
    std::vector<CountPiece> pieces;
    long long count = 0;
    std::size_t i = 0;
    std::size_t j = 0;
    while (i < starts.size() || j < ends.size())
    {
        const long long at = i < starts.size() && starts[i] < ends[j] ? starts[i] : ends[j];
        for (; i < starts.size() && starts[i] == at; ++i)
            ++count;
        for (; j < ends.size() && ends[j] == at; ++j)
            --count;
        if (count > 0)
        {
            const long long next = i < starts.size() && starts[i] < ends[j] ? starts[i] : ends[j];
            pieces.push_back({at, next - 1, count});
        }
    }
    return pieces;
}

/** How many distinct keys cover each index, from (key, covered indices) pairs: the pieces of positive count, in
    increasing order. A key's overlapping ranges are merged first, so each key counts once per index. */
std::vector<CountPiece> distinctCover(std::vector<Cover> covers)
{
    sortByKeyAndStart(covers);
    std::vector<long long> starts;  // where a key's run of covered indices starts
    std::vector<long long> ends;    // the index after it ends
    for (std::size_t i = 0; i < covers.size();)
    {
        const long long key = covers[i].first;
        IndexRange run = covers[i].second;
        for (++i; i < covers.size() && covers[i].first == key; ++i)
        {
            if (covers[i].second.lo <= run.hi + 1)
            {
                run.hi = std::max(run.hi, covers[i].second.hi);
                continue;
            }
            starts.push_back(run.lo);
            ends.push_back(run.hi + 1);
            run = covers[i].second;
        }
        starts.push_back(run.lo);
        ends.push_back(run.hi + 1);
    }
    std::sort(starts.begin(), starts.end());
    std::sort(ends.begin(), ends.end());
    return coverPieces(starts, ends);
}

/** The count of the piece holding index k, 0 where none does. */
long long countAt(const std::vector<CountPiece> &pieces, long long k)
{
    const auto it = std::upper_bound(pieces.begin(), pieces.end(), k,
                                     [](long long index, const CountPiece &p) { return index < p.lo; });
    return it != pieces.begin() && std::prev(it)->hi >= k ? std::prev(it)->count : 0;
}

/** How the points of one side are used, per radius index: pedestrians passing, frames busy. */
struct SideUse
{
    std::vector<CountPiece> pedestrians;
    std::vector<CountPiece> busyFrames;
};

/** How many distinct pedestrians (byFrame false) or frames (true) have a sample closer than `within` to each
    index's point on the side. Consecutive samples of a pedestrian usually cover overlapping indices: they are joined
    as they come, so that the sort sees one entry per run. */
std::vector<CountPiece> coverCounts(const std::vector<Sample> &samples, const Eigen::Vector2d &center, int side,
                                    double within, long long kMax, bool byFrame)
{
    std::vector<Cover> covers;
    for (const Sample &s : samples)
        if (const auto range = coveredIndices(s.position, center, side, within, kMax))
        {
            const long long key = byFrame ? s.frame : s.id;
            if (!covers.empty() && covers.back().first == key && range->lo <= covers.back().second.hi + 1 &&
                range->hi + 1 >= covers.back().second.lo)
            {
                covers.back().second.lo = std::min(covers.back().second.lo, range->lo);
                covers.back().second.hi = std::max(covers.back().second.hi, range->hi);
            }
            else
                covers.emplace_back(key, *range);
        }
    return distinctCover(std::move(covers));
}

/** The indices walked by at least WALKED_BY pedestrians. */
std::vector<IndexRange> walkedIndices(const std::vector<CountPiece> &pedestrians)
{
    std::vector<IndexRange> ranges;
    for (const CountPiece &p : pedestrians)
        if (p.count >= WALKED_BY)
            ranges.push_back({p.lo, p.hi});
    return ranges;
}

/** The indices at which a side is acceptable: walked by enough pedestrians and busy in at most BUSY_SHARE of the
    frames (frames: how many the sequence spans). */
std::vector<IndexRange> acceptableIndices(const SideUse &use, double frames)
{
    std::vector<IndexRange> tooBusy;
    for (const CountPiece &b : use.busyFrames)
        if (static_cast<double>(b.count) / frames > BUSY_SHARE)
            tooBusy.push_back({b.lo, b.hi});
    std::vector<IndexRange> ranges;
    std::size_t j = 0;
    for (const CountPiece &p : use.pedestrians)
    {
        if (p.count < WALKED_BY)
            continue;
        long long from = p.lo;
        while (j < tooBusy.size() && tooBusy[j].hi < from)
            ++j;
        for (std::size_t i = j; i < tooBusy.size() && tooBusy[i].lo <= p.hi && from <= p.hi; ++i)
        {
            if (tooBusy[i].lo > from)
                ranges.push_back({from, tooBusy[i].lo - 1});
            from = std::max(from, tooBusy[i].hi + 1);
        }
        if (from <= p.hi)
            ranges.push_back({from, p.hi});
    }
    return ranges;
}

/** The largest index in both increasing lists of disjoint ranges. */
std::optional<long long> largestCommon(const std::vector<IndexRange> &a, const std::vector<IndexRange> &b)
{
    auto i = a.rbegin();
    auto j = b.rbegin();
    while (i != a.rend() && j != b.rend())
    {
        const long long hi = std::min(i->hi, j->hi);
        if (hi >= std::max(i->lo, j->lo))
            return hi;
        if (i->lo > j->lo)
            ++i;
        else
            ++j;
    }
    return std::nullopt;
}

/** The q-quantile (0 <= q <= 1) of values by linear interpolation between order statistics (numpy's default). */
double percentile(std::vector<double> values, double q)
{
    std::sort(values.begin(), values.end());
    const double h = q * static_cast<double>(values.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

/** The box of the 2nd-98th percentiles of the annotated positions, per axis. */
std::pair<Eigen::Vector2d, Eigen::Vector2d> percentileBox(const std::vector<EthUcyReader::Annotation> &annotations)
{
    std::vector<double> xs;
    std::vector<double> ys;
    xs.reserve(annotations.size());
    ys.reserve(annotations.size());
    for (const EthUcyReader::Annotation &a : annotations)
    {
        xs.push_back(a.position.x());
        ys.push_back(a.position.y());
    }
    return {Eigen::Vector2d(percentile(xs, 0.02), percentile(ys, 0.02)),
            Eigen::Vector2d(percentile(xs, 0.98), percentile(ys, 0.98))};
}

/** The samples of the tracks closer than `reach` to the centre's horizontal line (no other covers a start or goal),
    with their frames (time x rate, rounded); *frames gets how many frames all samples span. */
std::vector<Sample> samplesNear(const world::MovingObstacles &tracks, double centerY, double reach, double rate,
                                double *frames)
{
    std::vector<Sample> samples;
    long long first = std::numeric_limits<long long>::max();
    long long last = std::numeric_limits<long long>::min();
    for (const world::ObstacleTrack &track : tracks.tracks())
        for (std::size_t i = 0; i < track.times().size(); ++i)
        {
            const long long frame = std::llround(track.times()[i] * rate);
            first = std::min(first, frame);
            last = std::max(last, frame);
            if (std::abs(track.positions()[i].y() - centerY) < reach)
                samples.push_back({track.positions()[i], frame, track.id()});
        }
    *frames = static_cast<double>(last - first + 1);
    return samples;
}

/** The largest radius index at which both sides are acceptable, with what each side's points are used by. The
    pedestrians come first: where no index is walked on both sides, the busy frames are not counted. */
std::optional<long long> largestAcceptable(const std::vector<Sample> &samples, const Eigen::Vector2d &center,
                                           long long kMax, double frames, double safeDistance, SideUse *start,
                                           SideUse *goal)
{
    start->pedestrians = coverCounts(samples, center, START_SIDE, WALKED_WITHIN, kMax, false);
    goal->pedestrians = coverCounts(samples, center, GOAL_SIDE, WALKED_WITHIN, kMax, false);
    if (!largestCommon(walkedIndices(start->pedestrians), walkedIndices(goal->pedestrians)))
        return std::nullopt;
    start->busyFrames = coverCounts(samples, center, START_SIDE, safeDistance, kMax, true);
    goal->busyFrames = coverCounts(samples, center, GOAL_SIDE, safeDistance, kMax, true);
    return largestCommon(acceptableIndices(*start, frames), acceptableIndices(*goal, frames));
}

/** What a side's point at index k is used by, for the description. */
std::string describeUse(const SideUse &use, long long k, double frames, double safeDistance)
{
    return std::to_string(countAt(use.pedestrians, k)) + " pedestrians within " + formatNumber(WALKED_WITHIN) +
           " m, " + formatNumber(100.0 * static_cast<double>(countAt(use.busyFrames, k)) / frames, "%.0f") +
           " % of frames within " + formatNumber(safeDistance) + " m";
}
}  // namespace

BoundaryCircleRule::BoundaryCircleRule(double safeDistance, double sampleRate)
  : safeDistance_(safeDistance), sampleRate_(sampleRate)
{
}

Circle BoundaryCircleRule::choose(const std::vector<EthUcyReader::Annotation> &annotations,
                                  const world::MovingObstacles &tracks, const std::string &path, std::string *why) const
{
    const auto [lower, upper] = percentileBox(annotations);
    const Eigen::Vector2d center = (0.5 * (lower + upper) * 100.0).array().round() / 100.0;
    const double halfWidth = 0.5 * (upper.x() - lower.x());
    const std::string box = "[" + formatNumber(lower.x()) + ", " + formatNumber(upper.x()) + "] x [" +
                            formatNumber(lower.y()) + ", " + formatNumber(upper.y()) + "]";
    const auto kMax = static_cast<long long>(std::floor(halfWidth / RADIUS_STEP + 1e-9));
    if (tracks.size() >= static_cast<std::size_t>(WALKED_BY) && kMax >= 1)
    {
        double frames = 0.0;
        const double reach = std::max(WALKED_WITHIN, safeDistance_) + 1e-6;
        const std::vector<Sample> samples = samplesNear(tracks, center.y(), reach, sampleRate_, &frames);
        SideUse start;
        SideUse goal;
        if (const auto k = largestAcceptable(samples, center, kMax, frames, safeDistance_, &start, &goal))
        {
            *why = "the shipped sequences' rule (docs/SEQUENCES.md): centre of the 2nd-98th percentile box " + box +
                   ", the largest radius up to half its width (" + formatNumber(halfWidth) +
                   " m) with a walkable, mostly free start (" + describeUse(start, *k, frames, safeDistance_) +
                   ") and goal (" + describeUse(goal, *k, frames, safeDistance_) + ")";
            return Circle{center, static_cast<double>(*k) * RADIUS_STEP};
        }
    }
    throw world::InputError(path +
                     ": no boundary circle by the sequences' rule: no radius up to half the width of the "
                     "2nd-98th percentile box " +
                     box + " has a start and a goal that at least " + std::to_string(WALKED_BY) +
                     " pedestrians pass and that are free in " + formatNumber(100.0 * (1.0 - BUSY_SHARE), "%.0f") +
                     " % of the frames; give one with --set circle=cx,cy,r");
}
}  // namespace stplan::scenarios::detail
