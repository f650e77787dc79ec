#pragma once

#include <random>

#include "stplan/world/MovingObstacles.h"

namespace stplan::test
{
/** Random moving discs in [0, 10]^2 over [0, 6] s: half are constant-velocity predictions (one sample and a tail),
    half are piecewise-linear tracks with a turn every 0.4 s, some with a jump, some appearing late. */
inline world::MovingObstacles randomObstacles(std::mt19937_64 &engine, int count, double radius)
{
    std::uniform_real_distribution<double> position(0.0, 10.0);
    std::uniform_real_distribution<double> velocity(-1.5, 1.5);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    world::MovingObstacles obstacles;
    for (int i = 0; i < count; ++i)
    {
        world::ObstacleTrack track(i, radius);
        if (i % 2 == 0)
        {
            track.addSample(0.0, {position(engine), position(engine)});
            track.setTailVelocity({velocity(engine), velocity(engine)});
        }
        else
        {
            const double appear = unit(engine) < 0.3 ? 2.0 * unit(engine) : 0.0;
            Eigen::Vector2d p(position(engine), position(engine));
            for (double t = appear; t <= 6.0; t += 0.4)
            {
                track.addSample(t, p);
                if (unit(engine) < 0.05)
                {
                    p = Eigen::Vector2d(position(engine), position(engine));
                    track.addSample(t, p);  // a jump
                }
                p += 0.4 * Eigen::Vector2d(velocity(engine), velocity(engine));
            }
        }
        obstacles.add(track);
    }
    return obstacles;
}
}  // namespace stplan::test
