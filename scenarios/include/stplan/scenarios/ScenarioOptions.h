#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace stplan::scenarios
{
/** \brief Options for building a scenario by name. Keys not set keep the scenario's own defaults (DESIGN.md
    Section 7). Set from the command line with `--set key=value`. */
struct ScenarioOptions
{
    /** Seed of the simulation's obstacle process. */
    std::uint64_t seed{1};
    /** Overrides by key: obstacles, speed_min, speed_max, safe_distance, v_max, size, duration (simulation);
        period, safe_distance, v_max (sequences). Values are parsed, and checked, by the scenario that reads them. */
    std::map<std::string, std::string> overrides;
};
}  // namespace stplan::scenarios
