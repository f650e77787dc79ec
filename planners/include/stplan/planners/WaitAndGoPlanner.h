#pragma once

// Kept for one release: include "stplan/planners/reactive/WaitAndGoPlanner.h" instead.
#include "stplan/planners/reactive/WaitAndGoPlanner.h"
