#pragma once

namespace stplan::test
{
/** How many times slower the sanitizer build (cmake -DSTPLAN_SANITIZE=ON) runs a test's inner loop than Release,
    roughly: ASan and UBSan instrument every memory access and arithmetic operation, and the suite builds at -O1. */
#ifdef STPLAN_SANITIZE
inline constexpr int SANITIZER_SLOWDOWN = 10;
#else
inline constexpr int SANITIZER_SLOWDOWN = 1;
#endif

/** count repetitions of a statistical test in Release, count / SANITIZER_SLOWDOWN (at least 1) under the
    sanitizers: there the point is memory and arithmetic errors on every code path, which far fewer repetitions
    reach, and the Release suite keeps the full count. */
inline constexpr int repetitions(int count)
{
    return count / SANITIZER_SLOWDOWN > 0 ? count / SANITIZER_SLOWDOWN : 1;
}
}  // namespace stplan::test
