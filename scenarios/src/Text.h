#pragma once

#include <Eigen/Core>
#include <string>

namespace stplan::scenarios::detail
{
/** \brief The whole content of the file at path, bytes as they are. Throws stplan::world::InputError("PATH: cannot
   open") for a file that cannot be opened, world::InputError("PATH: cannot open (it is a directory)") for a directory
   and world::InputError("PATH: cannot read") when reading fails part way, and world::InputError("PATH: larger than the
   limit of 64 MiB for an input file") beyond InputLimits::MAX_FILE_BYTES (it reads no further, so /dev/zero ends too).
 */
std::string readFile(const std::string &path);

/** \brief value printed with the printf format (one double conversion), as the readers' messages and descriptions
    write numbers. */
std::string formatNumber(double value, const char *format = "%g");

/** \brief "(x, y)" with both coordinates as formatNumber() writes them. */
std::string formatPoint(const Eigen::Vector2d &p);
}  // namespace stplan::scenarios::detail
