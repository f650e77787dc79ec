#pragma once

#include <string>

#include "stplan/spaces/Exception.h"

namespace stplan::test
{
/** The message of the stplan::InputError that call() throws, or "(no error)" when it throws none. */
template <class Call>
std::string inputErrorOf(Call &&call)
{
    try
    {
        call();
    }
    catch (const InputError &e)
    {
        return e.what();
    }
    return "(no error)";
}

/** The message of the stplan::Exception that call() throws, or "(no error)" when it throws none. */
template <class Call>
std::string exceptionOf(Call &&call)
{
    try
    {
        call();
    }
    catch (const Exception &e)
    {
        return e.what();
    }
    return "(no error)";
}

/** The setting named by the stplan::SettingError that call() throws, "(another error)" for another InputError and
    "(no error)" when it throws none. */
template <class Call>
std::string settingOf(Call &&call)
{
    try
    {
        call();
    }
    catch (const SettingError &e)
    {
        return e.setting();
    }
    catch (const InputError &)
    {
        return "(another error)";
    }
    return "(no error)";
}
}  // namespace stplan::test
