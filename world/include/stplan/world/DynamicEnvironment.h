#pragma once

#include <memory>
#include <utility>

#include "stplan/world/MovingObstacleGrid.h"
#include "stplan/world/MovingObstacles.h"
#include "stplan/world/StaticObstacles.h"
#include "stplan/world/WorkspaceBoundary.h"

namespace stplan::world
{
class DynamicEnvironment;
using DynamicEnvironmentPtr = std::shared_ptr<DynamicEnvironment>;

/** \brief What a planner knows of the world during one planning call: the workspace boundary and the moving
    obstacles it believes in (a constant-velocity prediction, or the ground truth for an oracle or for scoring).
    The validity checker and the motion validator share one of these; a closed-loop runner replaces the obstacles
    between planning calls with setObstacles(). */
class DynamicEnvironment
{
public:
    DynamicEnvironment(WorkspaceBoundary boundary, MovingObstacles obstacles)
        : boundary_(std::move(boundary)), obstacles_(std::move(obstacles)), grid_(obstacles_)
    {
    }

    const WorkspaceBoundary &boundary() const { return boundary_; }
    const MovingObstacles &obstacles() const { return obstacles_; }
    void setObstacles(MovingObstacles obstacles)
    {
        obstacles_ = std::move(obstacles);
        grid_ = MovingObstacleGrid(obstacles_);
    }

    /** \brief obstacles().isMotionClear(p0, t0, p1, t1, hint), through a broad phase of the obstacles
        (MovingObstacleGrid): the same answer, from the same exact tests, of far fewer obstacles. */
    bool isMotionClear(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1, double t1,
                       std::size_t *hint) const
    {
        return grid_.isMotionClear(obstacles_, p0, t0, p1, t1, hint);
    }

    /** \brief The static polygons (walls, furniture), checked next to the moving discs; empty by default. They
        belong to the map, not to a prediction, so setObstacles() leaves them alone. */
    const StaticObstacles &staticObstacles() const { return staticObstacles_; }
    void setStaticObstacles(StaticObstacles staticObstacles) { staticObstacles_ = std::move(staticObstacles); }

private:
    WorkspaceBoundary boundary_;
    MovingObstacles obstacles_;
    MovingObstacleGrid grid_;
    StaticObstacles staticObstacles_;
};
}  // namespace stplan::world
