#pragma once

// Kept for one release: include "stplan/planners/reference/SpaceTimeRRTstar.h" instead.
#include "stplan/planners/reference/SpaceTimeRRTstar.h"
