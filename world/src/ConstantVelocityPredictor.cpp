#include "stplan/world/ConstantVelocityPredictor.h"

namespace stplan::world
{
MovingObstacles ConstantVelocityPredictor::predict(const Observation &observation) const
{
    MovingObstacles prediction;
    prediction.tracks().reserve(observation.obstacles.size());
    for (const auto &o : observation.obstacles)
    {
        ObstacleTrack track(o.id, o.radius);
        track.addSample(observation.time, o.position);
        track.setTailVelocity(o.velocity);
        prediction.add(std::move(track));
    }
    return prediction;
}
}  // namespace stplan::world
