#pragma once

// Kept for one release: include "stplan/world/SegmentDistance.h" and use stplan::world instead.
#include "stplan/world/SegmentDistance.h"

namespace stplan::ext
{
namespace segment_distance = world::segment_distance;
}  // namespace stplan::ext
