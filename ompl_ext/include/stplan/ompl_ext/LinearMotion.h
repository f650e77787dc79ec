#pragma once

// Kept for one release: include "stplan/world/LinearMotion.h" and use stplan::world instead.
#include "stplan/world/LinearMotion.h"

namespace stplan::ext
{
using world::LinearMotion;
}  // namespace stplan::ext
