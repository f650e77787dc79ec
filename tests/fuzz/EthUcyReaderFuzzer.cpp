// libFuzzer harness for a dataset file in the ETH/UCY layout, read the way `stplan eval --scenario FILE` reads it
// (ScenarioCatalog: the reader, the resampling and the boundary circle by the sequences' rule): any bytes either
// become a scenario or raise stplan::world::InputError. Anything else (another exception, a crash, a sanitizer report, a
// hang or a slow input, an allocation beyond the fuzzer's limit, a track whose motion is not finite) is a defect.
#include <cstddef>
#include <cstdint>

#include "CheckTracks.h"
#include "FuzzInput.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/world/Exception.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    static const stplan::fuzz::FuzzInput input(".txt");
    try
    {
        // A dataset path needs no data directory.
        const auto scenario = stplan::scenarios::ScenarioCatalog("/nonexistent").load(input.write(data, size));
        stplan::fuzz::checkTracks(scenario.world.groundTruth());
    }
    catch (const stplan::world::InputError &)
    {
    }
    return 0;
}
