#pragma once

// Kept for one release: include "stplan/world/Observation.h" and use stplan::world instead.
#include "stplan/world/Observation.h"

namespace stplan::ext
{
using world::Observation;
using world::ObstacleObservation;
}  // namespace stplan::ext
