#pragma once

// Kept for one release: include "stplan/world/ObstacleTrack.h" and use stplan::world instead.
#include "stplan/world/ObstacleTrack.h"

namespace stplan::ext
{
using world::ObstacleTrack;
}  // namespace stplan::ext
