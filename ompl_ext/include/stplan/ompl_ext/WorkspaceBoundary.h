#pragma once

// Kept for one release: include "stplan/world/WorkspaceBoundary.h" and use stplan::world instead.
#include "stplan/world/WorkspaceBoundary.h"

namespace stplan::ext
{
using world::WorkspaceBoundary;
}  // namespace stplan::ext
