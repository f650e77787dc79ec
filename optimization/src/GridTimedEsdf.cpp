#include "stplan/optimization/GridTimedEsdf.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "stplan/world/Exception.h"

namespace stplan::optimization
{
namespace
{
/** Stands for "no site" in the squared-distance transform (finite, so that differences stay defined). */
constexpr double NO_SITE = 1e20;
/** The stored distance where a slice has no obstacle at all, m. */
constexpr double FAR = 1e9;

/** Felzenszwalb-Huttenlocher 1-D squared Euclidean distance transform of f (n values, spacing 1) into d. */
void transform1d(const double *f, int n, double *d, int *v, double *z)
{
    int k = 0;
    v[0] = 0;
    z[0] = -std::numeric_limits<double>::infinity();
    z[1] = std::numeric_limits<double>::infinity();
    for (int q = 1; q < n; ++q)
    {
        double s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
        while (s <= z[k])
        {
            --k;
            s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
        }
        ++k;
        v[k] = q;
        z[k] = s;
        z[k + 1] = std::numeric_limits<double>::infinity();
    }
    k = 0;
    for (int q = 0; q < n; ++q)
    {
        while (z[k + 1] < q)
            ++k;
        d[q] = (double(q) - v[k]) * (double(q) - v[k]) + f[v[k]];
    }
}

/** Squared distance (in cells) from every cell to the nearest cell where site is true. */
std::vector<double> squaredDistanceTo(const std::vector<char> &site, bool siteValue, int columns, int rows)
{
    const int n = std::max(columns, rows);
    std::vector<double> grid(site.size());
    for (std::size_t i = 0; i < site.size(); ++i)
        grid[i] = (site[i] != 0) == siteValue ? 0.0 : NO_SITE;
    std::vector<double> f(n), d(n), z(n + 1);
    std::vector<int> v(n);
    for (int c = 0; c < columns; ++c)
    {
        for (int r = 0; r < rows; ++r)
            f[r] = grid[r * columns + c];
        transform1d(f.data(), rows, d.data(), v.data(), z.data());
        for (int r = 0; r < rows; ++r)
            grid[r * columns + c] = d[r];
    }
    for (int r = 0; r < rows; ++r)
    {
        transform1d(&grid[r * columns], columns, d.data(), v.data(), z.data());
        std::copy(d.begin(), d.begin() + columns, grid.begin() + r * columns);
    }
    return grid;
}

/** The cells of the grid: centres and the cell ranges that boxes cover. */
struct CellGrid
{
    Eigen::Vector2d lower;
    double resolution;
    int columns;
    int rows;

    Eigen::Vector2d centre(int c, int r) const
    {
        return Eigen::Vector2d(lower.x() + (c + 0.5) * resolution, lower.y() + (r + 0.5) * resolution);
    }
    /** The cells [first, last] along `axis` (count of them) whose centres may lie in [low, high]. */
    void cellRange(double low, double high, int count, int axis, int *first, int *last) const
    {
        *first = std::max(0, static_cast<int>(std::floor((low - lower[axis]) / resolution - 0.5)));
        *last = std::min(count - 1, static_cast<int>(std::ceil((high - lower[axis]) / resolution - 0.5)));
    }
};

/** The static layer: cells closer than its margin to some polygon. */
std::vector<char> staticOccupancy(const CellGrid &grid, const world::StaticObstacles &staticObstacles)
{
    const std::size_t cells = static_cast<std::size_t>(grid.columns) * static_cast<std::size_t>(grid.rows);
    std::vector<char> staticLayer(cells, 0);
    for (const auto &polygon : staticObstacles.polygons())
    {
        const Eigen::Vector2d low = polygon.lowerCorner() - Eigen::Vector2d::Constant(polygon.margin());
        const Eigen::Vector2d high = polygon.upperCorner() + Eigen::Vector2d::Constant(polygon.margin());
        int c0, c1, r0, r1;
        grid.cellRange(low.x(), high.x(), grid.columns, 0, &c0, &c1);
        grid.cellRange(low.y(), high.y(), grid.rows, 1, &r0, &r1);
        for (int r = r0; r <= r1; ++r)
            for (int c = c0; c <= c1; ++c)
                if (polygon.clearance(grid.centre(c, r)) < 0.0)
                    staticLayer[static_cast<std::size_t>(r) * grid.columns + c] = 1;
    }
    return staticLayer;
}

/** The occupied cells at time t: the static layer and the cells whose centres lie inside a disc there. */
std::vector<char> occupancyAt(const CellGrid &grid, const std::vector<char> &staticLayer,
                              const world::MovingObstacles &obstacles, double t)
{
    std::vector<char> occupied = staticLayer;
    Eigen::Vector2d o;
    for (const auto &track : obstacles.tracks())
    {
        if (!track.positionAt(t, &o))
            continue;
        const double radius = track.radius();
        int c0, c1, r0, r1;
        grid.cellRange(o.x() - radius, o.x() + radius, grid.columns, 0, &c0, &c1);
        grid.cellRange(o.y() - radius, o.y() + radius, grid.rows, 1, &r0, &r1);
        for (int r = r0; r <= r1; ++r)
            for (int c = c0; c <= c1; ++c)
                if ((grid.centre(c, r) - o).squaredNorm() < radius * radius)
                    occupied[static_cast<std::size_t>(r) * grid.columns + c] = 1;
    }
    return occupied;
}

/** The signed distance of each cell centre to the occupied cells' boundary, m (negative inside), into `value`
    (one per cell); at least one cell is occupied. */
void signedDistances(const CellGrid &grid, const std::vector<char> &occupied, std::vector<double> *value)
{
    const std::vector<double> outside = squaredDistanceTo(occupied, true, grid.columns, grid.rows);
    const std::vector<double> inside = squaredDistanceTo(occupied, false, grid.columns, grid.rows);
    for (std::size_t i = 0; i < value->size(); ++i)
    {
        if (occupied[i] != 0)
            (*value)[i] = inside[i] >= NO_SITE ? -FAR : -(std::sqrt(inside[i]) - 0.5) * grid.resolution;
        else
            (*value)[i] = (std::sqrt(outside[i]) - 0.5) * grid.resolution;
    }
}
}  // namespace

GridTimedEsdf::GridTimedEsdf(const Eigen::Vector2d &lower, const Eigen::Vector2d &upper,
                             const world::MovingObstacles &obstacles, const world::StaticObstacles &staticObstacles,
                             std::vector<double> sliceTimes, const Options &options)
    : lower_(lower),
      resolution_(options.resolution),
      sweptSamples_(options.sweptSamples),
      sliceTimes_(std::move(sliceTimes))
{
    if (!lower.allFinite() || !upper.allFinite() || !(upper.x() > lower.x()) || !(upper.y() > lower.y()))
        throw world::Exception("GridTimedEsdf: the rectangle needs finite corners with upper > lower");
    if (!std::isfinite(resolution_) || resolution_ <= 0.0)
        throw world::Exception("GridTimedEsdf: the resolution must be positive");
    if (sweptSamples_ < 1)
        throw world::Exception("GridTimedEsdf: sweptSamples must be at least 1");
    if (sliceTimes_.empty())
        throw world::Exception("GridTimedEsdf: at least one slice time is needed");
    for (std::size_t k = 0; k < sliceTimes_.size(); ++k)
        if (!std::isfinite(sliceTimes_[k]) || (k > 0 && !(sliceTimes_[k] > sliceTimes_[k - 1])))
            throw world::Exception("GridTimedEsdf: slice times must be finite and increasing");
    const Eigen::Vector2d extent = (upper - lower) / resolution_;
    if (extent.maxCoeff() > 1e5)
        throw world::Exception("GridTimedEsdf: more than 1e5 cells per axis; use a coarser resolution");
    columns_ = std::max(2, static_cast<int>(std::ceil(extent.x())));
    rows_ = std::max(2, static_cast<int>(std::ceil(extent.y())));
    const std::size_t cells = static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_);
    if (cells > MAX_CELLS_PER_SLICE)
        throw world::Exception("GridTimedEsdf: " + std::to_string(cells) +
                        " cells per slice, more than 4e6; use a coarser resolution or a smaller rectangle");
    if (static_cast<double>(cells) * static_cast<double>(sliceTimes_.size()) > static_cast<double>(MAX_CELLS))
        throw world::Exception("GridTimedEsdf: " + std::to_string(cells) + " cells times " +
                        std::to_string(sliceTimes_.size()) +
                        " slices, more than 2e8; use a coarser resolution, a smaller rectangle or fewer slices");

    const CellGrid grid{lower_, resolution_, columns_, rows_};
    const std::vector<char> staticLayer = staticOccupancy(grid, staticObstacles);
    values_.resize(sliceTimes_.size());
    for (std::size_t k = 0; k < sliceTimes_.size(); ++k)
    {
        const std::vector<char> occupied = occupancyAt(grid, staticLayer, obstacles, sliceTimes_[k]);
        std::vector<double> &value = values_[k];
        value.assign(cells, FAR);
        if (std::none_of(occupied.begin(), occupied.end(), [](char x) { return x != 0; }))
            continue;
        empty_ = false;
        signedDistances(grid, occupied, &value);
    }
}

double GridTimedEsdf::cellValue(std::size_t slice, int column, int row) const
{
    return values_.at(slice).at(static_cast<std::size_t>(row) * columns_ + column);
}

double GridTimedEsdf::sliceValue(std::size_t slice, const Eigen::Vector2d &p, Eigen::Vector2d *gradient) const
{
    const std::vector<double> &v = values_[slice];
    // Continuous cell coordinates of p, with cell centres at integers.
    const double u = (p.x() - lower_.x()) / resolution_ - 0.5;
    const double w = (p.y() - lower_.y()) / resolution_ - 0.5;
    const int c = std::clamp(static_cast<int>(std::floor(u)), 0, columns_ - 2);
    const int r = std::clamp(static_cast<int>(std::floor(w)), 0, rows_ - 2);
    const double fuRaw = u - c;
    const double fwRaw = w - r;
    const double fu = std::clamp(fuRaw, 0.0, 1.0);
    const double fw = std::clamp(fwRaw, 0.0, 1.0);
    const std::size_t i00 = static_cast<std::size_t>(r) * columns_ + c;
    const double v00 = v[i00];
    const double v10 = v[i00 + 1];
    const double v01 = v[i00 + columns_];
    const double v11 = v[i00 + columns_ + 1];
    const double value = (1 - fu) * (1 - fw) * v00 + fu * (1 - fw) * v10 + (1 - fu) * fw * v01 + fu * fw * v11;
    if (gradient != nullptr)
    {
        const double du = fuRaw == fu ? ((1 - fw) * (v10 - v00) + fw * (v11 - v01)) / resolution_ : 0.0;
        const double dw = fwRaw == fw ? ((1 - fu) * (v01 - v00) + fu * (v11 - v10)) / resolution_ : 0.0;
        *gradient = Eigen::Vector2d(du, dw);
    }
    return value;
}

double GridTimedEsdf::distance(const Eigen::Vector2d &p, double t, Eigen::Vector2d *gradient) const
{
    if (empty_)
    {
        if (gradient != nullptr)
            gradient->setZero();
        return std::numeric_limits<double>::infinity();
    }
    const auto it = std::upper_bound(sliceTimes_.begin(), sliceTimes_.end(), t);
    if (it == sliceTimes_.begin() || it == sliceTimes_.end())
        return sliceValue(it == sliceTimes_.begin() ? 0 : sliceTimes_.size() - 1, p, gradient);
    const std::size_t k = static_cast<std::size_t>(it - sliceTimes_.begin()) - 1;
    const double weight = (t - sliceTimes_[k]) / (sliceTimes_[k + 1] - sliceTimes_[k]);
    Eigen::Vector2d g0;
    Eigen::Vector2d g1;
    const double v0 = sliceValue(k, p, gradient != nullptr ? &g0 : nullptr);
    if (weight <= 0.0)
    {
        if (gradient != nullptr)
            *gradient = g0;
        return v0;
    }
    const double v1 = sliceValue(k + 1, p, gradient != nullptr ? &g1 : nullptr);
    if (gradient != nullptr)
        *gradient = (1.0 - weight) * g0 + weight * g1;
    return (1.0 - weight) * v0 + weight * v1;
}

double GridTimedEsdf::sweptDistance(const Eigen::Vector2d &p, const Eigen::Vector2d &v, double t, double duration,
                                    Eigen::Vector2d *gradientPosition, Eigen::Vector2d *gradientVelocity) const
{
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector2d bestGradient = Eigen::Vector2d::Zero();
    double bestTime = 0.0;
    for (int j = 0; j <= sweptSamples_; ++j)
    {
        const double s = duration * static_cast<double>(j) / sweptSamples_;
        Eigen::Vector2d g;
        const double value = distance(p + v * s, t + s, &g);
        if (value < best)
        {
            best = value;
            bestGradient = g;
            bestTime = s;
        }
    }
    if (gradientPosition != nullptr)
        *gradientPosition = bestGradient;
    if (gradientVelocity != nullptr)
        *gradientVelocity = bestTime * bestGradient;
    return best;
}
}  // namespace stplan::optimization
