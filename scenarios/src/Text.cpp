#include "Text.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "stplan/scenarios/InputLimits.h"
#include "stplan/world/Exception.h"

namespace stplan::scenarios::detail
{
std::string readFile(const std::string &path)
{
    std::error_code error;
    if (std::filesystem::is_directory(path, error))
        throw world::InputError(path + ": cannot open (it is a directory)");
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw world::InputError(path + ": cannot open");
    // Read at most one byte more than the limit, so that a device or pipe without end (/dev/zero) stops too.
    constexpr std::size_t LIMIT = InputLimits::MAX_FILE_BYTES;
    std::string text;
    char chunk[65536];
    while (text.size() <= LIMIT && in.read(chunk, sizeof(chunk)).gcount() > 0)
        text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (in.bad())
        throw world::InputError(path + ": cannot read");
    if (text.size() > LIMIT)
        throw world::InputError(path + ": larger than the limit of " + std::to_string(LIMIT >> 20) +
                                " MiB for an input file");
    return text;
}

std::string formatNumber(double value, const char *format)
{
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), format, value);
    return buffer;
}

std::string formatPoint(const Eigen::Vector2d &p)
{
    return "(" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ")";
}
}  // namespace stplan::scenarios::detail
