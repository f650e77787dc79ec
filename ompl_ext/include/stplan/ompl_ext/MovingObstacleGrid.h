#pragma once

// Kept for one release: include "stplan/world/MovingObstacleGrid.h" and use stplan::world instead.
#include "stplan/world/MovingObstacleGrid.h"

namespace stplan::ext
{
using world::MovingObstacleGrid;
}  // namespace stplan::ext
