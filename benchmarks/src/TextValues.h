#pragma once

#include <string>
#include <vector>

namespace stplan::benchmarks::detail
{
/** \brief The number `text` spells, finite; throws stplan::InputError "OPTION TEXT: not a finite number". */
double parseNumber(const std::string &text, const std::string &option);

/** \brief The whole number `text` spells, at least `minimum`; throws stplan::InputError naming the option. */
long long parseInteger(const std::string &text, const std::string &option, long long minimum);

/** \brief true for true/1/yes, false for false/0/no; throws stplan::InputError "OPTION TEXT: must be true or
    false". */
bool parseBool(const std::string &text, const std::string &option);

/** \brief The fields of text between the separators, as std::getline reads them: none for an empty text, and no
    empty field after a separator that ends the text. */
std::vector<std::string> splitFields(const std::string &text, char separator);
}  // namespace stplan::benchmarks::detail
