#pragma once

#include <ompl/util/Exception.h>

#include <string>

namespace stplan
{
/** \brief Thrown when a constructor, setter or setup() finds a bad configuration. Derives from ompl::Exception so
    that code written against OMPL catches it as it catches OMPL's own. */
class Exception : public ompl::Exception
{
public:
    explicit Exception(const std::string &what) : ompl::Exception(what) {}
};

/** \brief Bad user input: a malformed file, an unknown name, an out-of-range option. The message names the file and
    line or the option, so that the command-line tool can print it as one line and exit with code 2. */
class InputError : public Exception
{
public:
    explicit InputError(const std::string &what) : Exception(what) {}
};
}  // namespace stplan
