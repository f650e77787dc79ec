#pragma once

// Kept for one release: include "stplan/world/MovingObstacles.h" and use stplan::world instead.
#include "stplan/world/MovingObstacles.h"

namespace stplan::ext
{
using world::MovingObstacles;
}  // namespace stplan::ext
