#include "TextValues.h"

#include <ompl/util/String.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "stplan/world/Exception.h"

namespace stplan::benchmarks::detail
{
double parseNumber(const std::string &text, const std::string &option)
{
    char *end = nullptr;
    errno = 0;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value))
        throw world::InputError(option + " " + text + ": not a finite number");
    return value;
}

long long parseInteger(const std::string &text, const std::string &option, long long minimum, long long maximum)
{
    char *end = nullptr;
    errno = 0;
    const long long value = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
        throw world::InputError(option + " " + text + ": not a whole number");
    if (value < minimum)
        throw world::InputError(option + " " + text + ": must be at least " + std::to_string(minimum));
    if (value > maximum)
        throw world::InputError(option + " " + text + ": must be at most " + std::to_string(maximum));
    return value;
}

double parseNumberIn(const std::string &text, const std::string &option, double minimum, double maximum)
{
    const double value = parseNumber(text, option);
    if (value < minimum || value > maximum)
        throw world::InputError(option + " " + text + ": must be in [" + numberText(minimum) + ", " +
                                numberText(maximum) + "]");
    return value;
}

std::string numberText(double value)
{
    if (std::abs(value) < 1e15 && value == std::floor(value))
        return std::to_string(static_cast<long long>(value));
    return ompl::toString(value);
}

void writeTextFile(const std::string &path, const std::string &text, const std::string &option)
{
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    const bool written = static_cast<bool>(out);
    out.close();
    if (!written || out.fail())
        throw world::InputError(option + ": cannot write " + path);
}

bool parseBool(const std::string &text, const std::string &option)
{
    if (text == "true" || text == "1" || text == "yes")
        return true;
    if (text == "false" || text == "0" || text == "no")
        return false;
    throw world::InputError(option + " " + text + ": must be true or false");
}

std::vector<std::string> splitFields(const std::string &text, char separator)
{
    std::vector<std::string> fields;
    std::stringstream stream(text);
    std::string field;
    while (std::getline(stream, field, separator))
        fields.push_back(field);
    return fields;
}
}  // namespace stplan::benchmarks::detail
