#pragma once

#include <Eigen/Core>

namespace stplan::world
{
/** \brief Motion at constant velocity over the closed time interval [timeBegin, timeEnd] (s): the position at time t
    is position + velocity * (t - timeBegin). A zero-length interval is an instant. */
struct LinearMotion
{
    double timeBegin{0.0};
    double timeEnd{0.0};
    /** Position at timeBegin, m. */
    Eigen::Vector2d position{0.0, 0.0};
    /** Velocity, m/s. */
    Eigen::Vector2d velocity{0.0, 0.0};

    Eigen::Vector2d at(double t) const { return position + velocity * (t - timeBegin); }
};
}  // namespace stplan::world
