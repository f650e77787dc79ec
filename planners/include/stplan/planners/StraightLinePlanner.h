#pragma once

// Kept for one release: include "stplan/planners/reference/StraightLinePlanner.h" instead.
#include "stplan/planners/reference/StraightLinePlanner.h"
