#pragma once

// Kept for one release: include "stplan/planners/reactive/VelocityObstaclePlanner.h" instead.
#include "stplan/planners/reactive/VelocityObstaclePlanner.h"
