#pragma once

// Kept for one release: include "stplan/planners/wrappers/ValidatedPlanner.h" instead.
#include "stplan/planners/wrappers/ValidatedPlanner.h"
