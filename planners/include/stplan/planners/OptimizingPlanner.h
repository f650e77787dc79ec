#pragma once

// Kept for one release: include "stplan/planners/wrappers/OptimizingPlanner.h" instead.
#include "stplan/planners/wrappers/OptimizingPlanner.h"
