#include "TextValues.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "stplan/spaces/Exception.h"

namespace stplan::benchmarks::detail
{
double parseNumber(const std::string &text, const std::string &option)
{
    char *end = nullptr;
    errno = 0;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value))
        throw InputError(option + " " + text + ": not a finite number");
    return value;
}

long long parseInteger(const std::string &text, const std::string &option, long long minimum)
{
    char *end = nullptr;
    errno = 0;
    const long long value = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
        throw InputError(option + " " + text + ": not a whole number");
    if (value < minimum)
        throw InputError(option + " " + text + ": must be at least " + std::to_string(minimum));
    return value;
}

bool parseBool(const std::string &text, const std::string &option)
{
    if (text == "true" || text == "1" || text == "yes")
        return true;
    if (text == "false" || text == "0" || text == "no")
        return false;
    throw InputError(option + " " + text + ": must be true or false");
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
