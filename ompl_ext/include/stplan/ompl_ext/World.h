#pragma once

// Kept for one release: include "stplan/world/World.h" and use stplan::world instead.
#include "stplan/world/World.h"

namespace stplan::ext
{
using world::World;
}  // namespace stplan::ext
