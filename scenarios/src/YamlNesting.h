#pragma once

#include <string>

namespace stplan::scenarios::detail
{
/** \brief How deep a scenario file's collections may nest: the deepest the format uses is 5 (a polygon's vertex in
    static_obstacles), and a deeper file is refused before it is loaded, with its own message. */
constexpr int MAX_YAML_NESTING = 32;

/** \brief Reads the first YAML document of text as events (aliases are not expanded, so the cost is linear in its
    length) and throws stplan::world::InputError("PATH:LINE: nested deeper than 32 levels") at the first collection below
    MAX_YAML_NESTING levels. YAML syntax errors are left to the loader (YAML::Exception passes through). */
void checkYamlNesting(const std::string &text, const std::string &path);
}  // namespace stplan::scenarios::detail
