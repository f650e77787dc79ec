#pragma once

#include <Eigen/Core>
#include <vector>

namespace stplan::world
{
/** \brief One obstacle as the robot perceives it at one instant. */
struct ObstacleObservation
{
    int id{0};
    /** Centre-to-centre safe distance, m. */
    double radius{0.0};
    /** Position, m. */
    Eigen::Vector2d position{0.0, 0.0};
    /** Velocity estimated from the last two observations, m/s (zero for an obstacle seen for the first time). */
    Eigen::Vector2d velocity{0.0, 0.0};
};

/** \brief What the robot perceives at one instant: the obstacles present then. */
struct Observation
{
    double time{0.0};
    std::vector<ObstacleObservation> obstacles;
};
}  // namespace stplan::world
