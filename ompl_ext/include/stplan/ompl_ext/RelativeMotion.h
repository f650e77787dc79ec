#pragma once

// Kept for one release: include "stplan/world/RelativeMotion.h" and use stplan::world instead.
#include "stplan/world/RelativeMotion.h"

namespace stplan::ext
{
namespace relative_motion = world::relative_motion;
}  // namespace stplan::ext
