#pragma once

// Kept for one release: include "stplan/planners/frontend/StateTimeAStar.h" instead.
#include "stplan/planners/frontend/StateTimeAStar.h"
