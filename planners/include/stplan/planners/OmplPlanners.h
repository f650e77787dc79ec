#pragma once

// Kept for one release: include "stplan/planners/wrappers/OmplPlanners.h" instead.
#include "stplan/planners/wrappers/OmplPlanners.h"
