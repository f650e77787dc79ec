// libFuzzer harness for the ETH/UCY reader: any bytes either read into tracks or raise stplan::world::InputError.
// Anything else (another exception, a crash, a sanitizer report, a hang, an allocation beyond the fuzzer's
// limit, a track whose motion is not finite) is a defect.
#include <cstddef>
#include <cstdint>

#include "CheckTracks.h"
#include "FuzzInput.h"
#include "stplan/scenarios/EthUcyReader.h"
#include "stplan/world/Exception.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    static const stplan::fuzz::FuzzInput input(".txt");
    try
    {
        const auto obstacles = stplan::scenarios::EthUcyReader().read(input.write(data, size));
        stplan::fuzz::checkTracks(obstacles);
    }
    catch (const stplan::world::InputError &)
    {
    }
    return 0;
}
