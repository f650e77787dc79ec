#pragma once

// Kept for one release: include "stplan/planners/reactive/DynamicChannelPlanner.h" instead.
#include "stplan/planners/reactive/DynamicChannelPlanner.h"
