#pragma once

#include <memory>

#include "stplan/spaces/StateTimeSpace.h"

namespace stplan::test
{
/** A set-up StateTimeSpace whose bounds are all off the origin and differ from each other, so that a test can tell
    them apart: positions [-1, 9] x [2, 12] m, vMax 1.5 m/s, the time window [3, 8] s. */
inline std::shared_ptr<spaces::StateTimeSpace> offsetSpace()
{
    spaces::StateTimeSpace::Options options;
    options.positionMin = {-1.0, 2.0};
    options.positionMax = {9.0, 12.0};
    options.vMax = 1.5;
    options.timeMin = 3.0;
    options.timeMax = 8.0;
    auto space = std::make_shared<spaces::StateTimeSpace>(options);
    space->setup();
    return space;
}
}  // namespace stplan::test
