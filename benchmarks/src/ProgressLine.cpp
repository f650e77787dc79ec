#include "ProgressLine.h"

#include <unistd.h>

namespace stplan::benchmarks::detail
{
bool stderrIsTerminal()
{
    return ::isatty(STDERR_FILENO) == 1;
}
}  // namespace stplan::benchmarks::detail
