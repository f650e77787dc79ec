#pragma once

// Kept for one release: include "stplan/world/RobotLimits.h" and use stplan::world instead.
#include "stplan/world/RobotLimits.h"

namespace stplan::ext
{
using world::RobotLimits;
}  // namespace stplan::ext
