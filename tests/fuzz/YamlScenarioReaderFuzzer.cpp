// libFuzzer harness for a YAML scenario, read the way `stplan eval --scenario FILE.yaml` reads it (ScenarioCatalog,
// then YamlScenarioReader): any bytes either become a scenario or raise stplan::world::InputError. Anything else (another
// exception, a crash, a sanitizer report, a hang or a slow input, a track whose motion is not finite) is a defect.
#include <cstddef>
#include <cstdint>

#include "CheckTracks.h"
#include "FuzzInput.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/world/Exception.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    static const stplan::fuzz::FuzzInput input(".yaml");
    try
    {
        const auto scenario = stplan::scenarios::ScenarioCatalog("/nonexistent").load(input.write(data, size));
        stplan::fuzz::checkTracks(scenario.world.groundTruth());
    }
    catch (const stplan::world::InputError &)
    {
    }
    return 0;
}
