#pragma once

#include <string>

#include "stplan/world/Exception.h"

namespace stplan::test
{
/** The message of the stplan::world::InputError that call() throws, or "(no error)" when it throws none. */
template <class Call>
std::string inputErrorOf(Call &&call)
{
    try
    {
        call();
    }
    catch (const world::InputError &e)
    {
        return e.what();
    }
    return "(no error)";
}

/** The message of the stplan::world::Exception that call() throws, or "(no error)" when it throws none. */
template <class Call>
std::string exceptionOf(Call &&call)
{
    try
    {
        call();
    }
    catch (const world::Exception &e)
    {
        return e.what();
    }
    return "(no error)";
}

/** The setting named by the stplan::world::SettingError that call() throws, "(another error)" for another InputError and
    "(no error)" when it throws none. */
template <class Call>
std::string settingOf(Call &&call)
{
    try
    {
        call();
    }
    catch (const world::SettingError &e)
    {
        return e.setting();
    }
    catch (const world::InputError &)
    {
        return "(another error)";
    }
    return "(no error)";
}
}  // namespace stplan::test
