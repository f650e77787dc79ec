#include "stplan/world/World.h"

#include <algorithm>
#include <limits>

namespace stplan::world
{
World::World(WorkspaceBoundary boundary, MovingObstacles tracks)
    : boundary_(std::move(boundary)), tracks_(std::move(tracks))
{
    double begin = std::numeric_limits<double>::infinity();
    double end = -std::numeric_limits<double>::infinity();
    for (const auto &track : tracks_.tracks())
    {
        if (track.empty())
            continue;
        begin = std::min(begin, track.beginTime());
        end = std::max(end, track.times().back());
    }
    if (begin <= end)
    {
        timeBegin_ = begin;
        timeEnd_ = end;
    }
}

Observation World::observe(double t, double observationPeriod) const
{
    Observation observation;
    observation.time = t;
    Eigen::Vector2d now;
    Eigen::Vector2d before;
    for (const auto &track : tracks_.tracks())
    {
        if (!track.positionAt(t, &now))
            continue;
        ObstacleObservation o;
        o.id = track.id();
        o.radius = track.radius();
        o.position = now;
        // A track that jumped within the period (an obstacle re-entering elsewhere) looks to the robot like one
        // that has just appeared: the difference across the jump is no velocity.
        if (observationPeriod > 0.0 && !track.jumpsWithin(t - observationPeriod, t) &&
            track.positionAt(t - observationPeriod, &before))
            o.velocity = (now - before) / observationPeriod;
        observation.obstacles.push_back(o);
    }
    return observation;
}

MovingObstacles World::groundTruthWindow(double timeBegin, double timeEnd) const
{
    MovingObstacles window;
    for (const auto &track : tracks_.tracks())
    {
        ObstacleTrack clipped(track.id(), track.radius());
        double lastEnd = -std::numeric_limits<double>::infinity();
        track.forEachMotion(timeBegin, timeEnd,
                            [&](const LinearMotion &motion)
                            {
                                const Eigen::Vector2d begin = motion.position;
                                const Eigen::Vector2d end = motion.at(motion.timeEnd);
                                // Consecutive pieces share their end sample unless the track jumped in between.
                                if (clipped.empty() || motion.timeBegin != lastEnd ||
                                    (clipped.positions().back() - begin).norm() > 1e-12)
                                    clipped.addSample(motion.timeBegin, begin);
                                if (motion.timeEnd > motion.timeBegin)
                                    clipped.addSample(motion.timeEnd, end);
                                lastEnd = motion.timeEnd;
                            });
        if (!clipped.empty())
            window.add(std::move(clipped));
    }
    return window;
}
}  // namespace stplan::world
