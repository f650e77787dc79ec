#pragma once

#include "stplan/world/MovingObstacles.h"
#include "stplan/world/Observation.h"
#include "stplan/world/StaticObstacles.h"
#include "stplan/world/WorkspaceBoundary.h"

namespace stplan::world
{
/** \brief The ground truth of a scenario: the workspace boundary and every obstacle's track. It answers where the
    obstacles really are (for execution and scoring), what the robot observes at a time, and the true future over a
    window (what an oracle planner is given). Planners normally see only a prediction made from observations. */
class World
{
public:
    World(WorkspaceBoundary boundary, MovingObstacles tracks);

    const WorkspaceBoundary &boundary() const { return boundary_; }
    const MovingObstacles &groundTruth() const { return tracks_; }

    /** \brief The static polygons of the map (empty unless a scenario file gives some). They are known to the
        planner as they are: there is nothing to predict. */
    const StaticObstacles &staticObstacles() const { return staticObstacles_; }
    void setStaticObstacles(StaticObstacles staticObstacles) { staticObstacles_ = std::move(staticObstacles); }

    /** \brief The obstacles present at time t, with velocities estimated from their positions at t and at
        t - observationPeriod (zero when an obstacle was absent then, or jumped in between: it has just appeared
        where it is). observationPeriod in s, positive. */
    Observation observe(double t, double observationPeriod = 0.1) const;

    /** \brief The true motion of every obstacle present at some time in [timeBegin, timeEnd], restricted to that
        window (samples inside it plus the interpolated ends). */
    MovingObstacles groundTruthWindow(double timeBegin, double timeEnd) const;

    /** \brief Earliest and latest sample time of all tracks (0, 0 when there are none). */
    double timeBegin() const { return timeBegin_; }
    double timeEnd() const { return timeEnd_; }

private:
    WorkspaceBoundary boundary_;
    MovingObstacles tracks_;
    StaticObstacles staticObstacles_;
    double timeBegin_{0.0};
    double timeEnd_{0.0};
};
}  // namespace stplan::world
