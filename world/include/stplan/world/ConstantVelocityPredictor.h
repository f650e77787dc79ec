#pragma once

#include "stplan/world/MovingObstacles.h"
#include "stplan/world/Observation.h"

namespace stplan::world
{
/** \brief The paper's motion forecast: every observed obstacle keeps its estimated velocity forever from the time
    of the observation. Each predicted track is one sample at the observation time plus a tail velocity. */
class ConstantVelocityPredictor
{
public:
    MovingObstacles predict(const Observation &observation) const;
};
}  // namespace stplan::world
