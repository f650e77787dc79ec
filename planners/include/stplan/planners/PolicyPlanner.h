#pragma once

// Kept for one release: include "stplan/planners/reactive/PolicyPlanner.h" instead.
#include "stplan/planners/reactive/PolicyPlanner.h"
