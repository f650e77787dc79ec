#pragma once

// ValidatedPlanner lives in stplan::ext (ompl_ext) since StateTimeSetup wraps planners with it; this header keeps
// the name stplan::planners::ValidatedPlanner, under which it was first published, working.
#include "stplan/ompl_ext/ValidatedPlanner.h"

namespace stplan::planners
{
using ext::ValidatedPlanner;
using ext::ValidatedPlannerPtr;
}  // namespace stplan::planners
