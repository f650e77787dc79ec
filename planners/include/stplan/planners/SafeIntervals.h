#pragma once

// Kept for one release: include "stplan/planners/reference/SafeIntervals.h" instead.
#include "stplan/planners/reference/SafeIntervals.h"
