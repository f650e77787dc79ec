#pragma once

// Kept for one release: include "stplan/world/Exception.h" and use stplan::world instead.
#include "stplan/world/Exception.h"

namespace stplan
{
using world::Exception;
using world::InputError;
using world::SettingError;
using world::UnknownNameError;
}  // namespace stplan
