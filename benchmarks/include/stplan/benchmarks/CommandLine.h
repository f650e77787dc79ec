#pragma once

#include <string>
#include <vector>

namespace stplan::benchmarks
{
/** \brief The `stplan` command-line tool (docs/DESIGN.md Section 8): `stplan planners`, `stplan eval ...`.
    Returns the process exit code: 0 success, 2 bad arguments or input (one line on stderr naming the file, line
    or option), 1 internal error. */
int runCommandLine(const std::vector<std::string> &arguments);
}  // namespace stplan::benchmarks
