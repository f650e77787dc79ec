#pragma once

#include <string>
#include <vector>

namespace stplan::benchmarks::detail
{
/** \brief The number `text` spells, finite; throws stplan::world::InputError "OPTION TEXT: not a finite number". */
double parseNumber(const std::string &text, const std::string &option);

/** \brief The whole number `text` spells, in [minimum, maximum]; throws stplan::world::InputError naming the option for
    anything else (no digits, trailing characters, a value out of range: nothing is cut to fit). */
long long parseInteger(const std::string &text, const std::string &option, long long minimum, long long maximum);

/** \brief The number `text` spells, in [minimum, maximum]; throws stplan::world::InputError naming the option and the
    range otherwise. */
double parseNumberIn(const std::string &text, const std::string &option, double minimum, double maximum);

/** \brief A number as a message gives it: a whole number in full (1000000, not 1e+06), any other as ompl::toString
    does. */
std::string numberText(double value);

/** \brief Writes text to the file at path (replacing it) and checks every step: open, write, flush, close. Throws
    stplan::world::InputError "OPTION: cannot write PATH" on any failure (a full disk, a folder in the way, ...). */
void writeTextFile(const std::string &path, const std::string &text, const std::string &option);

/** \brief true for true/1/yes, false for false/0/no; throws stplan::world::InputError "OPTION TEXT: must be true or
    false". */
bool parseBool(const std::string &text, const std::string &option);

/** \brief The fields of text between the separators, as std::getline reads them: none for an empty text, and no
    empty field after a separator that ends the text. */
std::vector<std::string> splitFields(const std::string &text, char separator);
}  // namespace stplan::benchmarks::detail
