#pragma once

// Kept for one release: include "stplan/world/StaticPolygon.h" and use stplan::world instead.
#include "stplan/world/StaticPolygon.h"

namespace stplan::ext
{
using world::StaticPolygon;
}  // namespace stplan::ext
