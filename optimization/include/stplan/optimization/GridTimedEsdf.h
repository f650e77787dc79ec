#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "stplan/optimization/TimedEsdf.h"
#include "stplan/world/MovingObstacles.h"
#include "stplan/world/StaticObstacles.h"

namespace stplan::optimization
{
/** \brief A grid-backed Timed-ESDF: one signed Euclidean distance transform per time slice, interpolated. It
    exists for maps whose static obstacles have arbitrary shapes (anything that can be rasterised), where a
    closed form per obstacle is not available; for discs and polygons AnalyticTimedEsdf is exact and faster.

    Slice k covers the rectangle [lower, upper] at the resolution r and is built from an occupancy grid: a cell is
    occupied when its centre is inside a moving disc (at the slice's time) or closer than its margin to a static
    polygon. Two exact 1-D squared-distance transforms per axis (Felzenszwalb and Huttenlocher) give, for each cell
    centre, the distance to the nearest occupied centre outside and to the nearest free centre inside; the field is
    their difference shifted by r / 2, so that it approximates the signed distance minus the safe distance to
    within about r. Between cell centres the field is bilinear, between slices linear in time (held constant
    before the first and after the last slice); the gradient is the exact gradient of that interpolant, so it
    agrees with the value at the level of rounding.

    The swept query samples the robot's segment at sweptSamples + 1 points p + v s_j (times t + s_j) and returns the
    smallest value, with d/dp = grad and d/dv = s_j grad at that sample: an approximation, where the analytic field
    is exact; the optimizer's result is re-validated exactly in any case.

    Outside [lower, upper] the field is evaluated at the nearest point of the rectangle (the grid should cover the
    workspace, where the boundary term keeps the trajectory). */
class GridTimedEsdf : public TimedEsdf
{
public:
    /** \brief Construction options. */
    struct Options
    {
        /** Cell size, m, positive. Halving it quarters the speed of building a slice and halves the error. */
        double resolution{0.1};
        /** Samples of a swept query beyond its start, >= 1. More samples cost time and find thin contacts. */
        int sweptSamples{4};
    };

    /** \brief The most cells of one slice (32 MB of values). */
    static constexpr std::size_t MAX_CELLS_PER_SLICE = 4000000;
    /** \brief The most cells of all slices together (1.6 GB of values). */
    static constexpr std::size_t MAX_CELLS = 200000000;

    /** \brief Builds one slice per time in sliceTimes (s, increasing, at least one) over the rectangle [lower, upper]
        (m, upper > lower). Throws stplan::world::Exception on bad input, and before allocating anything when a slice would
        have more than MAX_CELLS_PER_SLICE cells or all slices more than MAX_CELLS (the optimizer then returns its
        input). */
    GridTimedEsdf(const Eigen::Vector2d &lower, const Eigen::Vector2d &upper, const world::MovingObstacles &obstacles,
                  const world::StaticObstacles &staticObstacles, std::vector<double> sliceTimes, const Options &options);

    double distance(const Eigen::Vector2d &p, double t, Eigen::Vector2d *gradient) const override;
    double sweptDistance(const Eigen::Vector2d &p, const Eigen::Vector2d &v, double t, double duration,
                         Eigen::Vector2d *gradientPosition, Eigen::Vector2d *gradientVelocity) const override;

    /** \brief Cells per row and per column. */
    int columns() const { return columns_; }
    int rows() const { return rows_; }
    /** \brief The stored value at cell (column, row) of slice k, m. */
    double cellValue(std::size_t slice, int column, int row) const;

private:
    /** Value and spatial gradient of slice k at p (bilinear). */
    double sliceValue(std::size_t slice, const Eigen::Vector2d &p, Eigen::Vector2d *gradient) const;

    Eigen::Vector2d lower_;
    double resolution_;
    int sweptSamples_;
    int columns_{0};
    int rows_{0};
    std::vector<double> sliceTimes_;
    /** Per slice, row-major values at cell centres; no obstacle at all is stored as a large finite distance. */
    std::vector<std::vector<double>> values_;
    bool empty_{true};
};
}  // namespace stplan::optimization
