#pragma once

// Kept for one release: include "stplan/world/ConstantVelocityPredictor.h" and use stplan::world instead.
#include "stplan/world/ConstantVelocityPredictor.h"

namespace stplan::ext
{
using world::ConstantVelocityPredictor;
}  // namespace stplan::ext
