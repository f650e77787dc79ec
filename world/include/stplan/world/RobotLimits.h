#pragma once

namespace stplan::world
{
/** \brief The robot's limits in a scenario. */
struct RobotLimits
{
    /** Speed limit per axis, m/s: |vx| <= vMax and |vy| <= vMax. */
    double vMax{1.8};
    /** Centre-to-centre safe distance C_s to every obstacle, m. */
    double safeDistance{0.3};
};
}  // namespace stplan::world
