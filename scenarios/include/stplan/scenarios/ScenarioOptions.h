#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace stplan::scenarios
{
/** \brief Options for building a scenario by name. Keys not set keep the scenario's own defaults (docs/DESIGN.md
    Section 7). A key the scenario does not know, or a value it rejects, throws stplan::world::SettingError naming the
   key (the command-line tool fills these from its settings). */
struct ScenarioOptions
{
    /** Seed of the simulation's obstacle process. */
    std::uint64_t seed{1};
    /** Overrides by key: obstacles, speed_min, speed_max, safe_distance, v_max, size, duration, world_per_trial
        (simulation); period, safe_distance, v_max (sequences and dataset files); safe_distance, v_max (YAML
        files). Values are parsed, and checked, by the scenario that reads them. */
    std::map<std::string, std::string> overrides;
};
}  // namespace stplan::scenarios
