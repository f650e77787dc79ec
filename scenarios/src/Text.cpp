#include "Text.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "stplan/spaces/Exception.h"

namespace stplan::scenarios::detail
{
std::string readFile(const std::string &path)
{
    std::error_code error;
    if (std::filesystem::is_directory(path, error))
        throw InputError(path + ": cannot open (it is a directory)");
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw InputError(path + ": cannot open");
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad())
        throw InputError(path + ": cannot read");
    return buffer.str();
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
