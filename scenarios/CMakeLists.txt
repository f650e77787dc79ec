# The scenario sources: the simulation generator and the ETH/UCY and YAML readers, the only code that reads
# scenario files. The tools and the tests link it; the planners and the optimizer do not (nor yaml-cpp). It builds
# on the world model alone, without OMPL.
stplan_add_library(scenarios
    src/SimulationGenerator.cpp
    src/EthUcyReader.cpp
    src/YamlScenarioReader.cpp
    src/YamlNesting.cpp
    src/ScenarioCatalog.cpp
    src/BoundaryCircleRule.cpp
    src/Text.cpp
)
target_link_libraries(stplan_scenarios PUBLIC stplan::world PRIVATE yaml-cpp stplan_warnings)
