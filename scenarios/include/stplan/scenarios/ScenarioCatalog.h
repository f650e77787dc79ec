#pragma once

#include <string>
#include <vector>

#include "stplan/scenarios/Scenario.h"
#include "stplan/scenarios/ScenarioOptions.h"

namespace stplan::scenarios
{
/** \brief The one place where scenario names and files are turned into Scenarios.

    A name is `sim` (the paper's 10 m x 10 m simulation), one of the seven ETH/UCY sequence names (read from the
    data directory), or a path: a file ending in .yaml or .yml is a hand-written scenario, anything else is read
    as an ETH/UCY-layout dataset. Bad input throws stplan::world::InputError with a one-line message naming the file and
    line, or the option. */
class ScenarioCatalog
{
public:
    /** \brief dataDirectory holds eth_ucy/ (the shipped sequences). */
    explicit ScenarioCatalog(std::string dataDirectory);

    Scenario load(const std::string &nameOrPath, const ScenarioOptions &options = ScenarioOptions()) const;

    /** \brief "sim" and the sequence names. */
    static std::vector<std::string> names();

private:
    std::string dataDirectory_;
};
}  // namespace stplan::scenarios
