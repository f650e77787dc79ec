#pragma once

// Kept for one release: include "stplan/world/StaticObstacles.h" and use stplan::world instead.
#include "stplan/world/StaticObstacles.h"

namespace stplan::ext
{
using world::StaticObstacles;
}  // namespace stplan::ext
