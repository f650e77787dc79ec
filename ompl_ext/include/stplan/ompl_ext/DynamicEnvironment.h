#pragma once

// Kept for one release: include "stplan/world/DynamicEnvironment.h" and use stplan::world instead.
#include "stplan/world/DynamicEnvironment.h"

namespace stplan::ext
{
using world::DynamicEnvironment;
using world::DynamicEnvironmentPtr;
}  // namespace stplan::ext
