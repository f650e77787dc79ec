#pragma once

// Kept for one release: include "stplan/planners/reference/SafeIntervalPlanner.h" instead.
#include "stplan/planners/reference/SafeIntervalPlanner.h"
