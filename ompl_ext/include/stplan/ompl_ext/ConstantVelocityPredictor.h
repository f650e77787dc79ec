#pragma once

#include "stplan/ompl_ext/MovingObstacles.h"
#include "stplan/ompl_ext/Observation.h"

namespace stplan::ext
{
/** \brief The paper's motion forecast: every observed obstacle keeps its estimated velocity forever from the time
    of the observation. Each predicted track is one sample at the observation time plus a tail velocity. */
class ConstantVelocityPredictor
{
public:
    MovingObstacles predict(const Observation &observation) const;
};
}  // namespace stplan::ext
