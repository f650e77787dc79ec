#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace stplan::world
{
/** \brief Thrown when a constructor, setter or setup() finds a bad configuration. Derives from std::runtime_error, as
    ompl::Exception does, so that the world model needs nothing of OMPL; ompl_ext's ValidatedPlanner catches it next
    to ompl::Exception. */
class Exception : public std::runtime_error
{
public:
    explicit Exception(const std::string &what) : std::runtime_error(what) {}
};

/** \brief Bad user input: a malformed file, an unknown name, an out-of-range option. The message names the file and
    line, or the setting (SettingError) or the unknown name (UnknownNameError), so that the command-line tool can
    print it as one line and exit with code 2. */
class InputError : public Exception
{
public:
    explicit InputError(const std::string &what) : Exception(what) {}
};

/** \brief A setting, given by name, with a value that is out of range or not one the reader knows (a scenario option
    such as v_max). what() reads "SETTING: PROBLEM", e.g. "v_max: must be a positive number (m/s), got 0"; a front
    end that spells settings its own way (the command-line tool) composes its line from setting() and problem(). */
class SettingError : public InputError
{
public:
    SettingError(const std::string &setting, const std::string &problem)
        : InputError(setting + ": " + problem), setting_(setting), problem_(problem)
    {
    }

    /** \brief The setting's name, e.g. "v_max". */
    const std::string &setting() const { return setting_; }

    /** \brief What is wrong with it, e.g. "must be a positive number (m/s), got 0". */
    const std::string &problem() const { return problem_; }

private:
    std::string setting_;
    std::string problem_;
};

/** \brief A name that a registry does not hold, e.g. a planner name. what() reads "unknown KIND 'NAME' (known: A,
    B)"; a front end composes its own line from kind(), name() and known(). */
class UnknownNameError : public InputError
{
public:
    /** \brief kind says what the name names ("planner"); known lists the names there are, in the registry's order. */
    UnknownNameError(const std::string &kind, const std::string &name, const std::vector<std::string> &known)
        : InputError("unknown " + kind + " '" + name + "' (known: " + joined(known) + ")"),
          kind_(kind),
          name_(name),
          known_(joined(known))
    {
    }

    /** \brief What the name names, e.g. "planner". */
    const std::string &kind() const { return kind_; }

    /** \brief The name that is not known. */
    const std::string &name() const { return name_; }

    /** \brief The known names, separated by ", ". */
    const std::string &known() const { return known_; }

private:
    static std::string joined(const std::vector<std::string> &names)
    {
        std::string list;
        for (const std::string &name : names)
            list += (list.empty() ? "" : ", ") + name;
        return list;
    }

    std::string kind_;
    std::string name_;
    std::string known_;
};
}  // namespace stplan::world
