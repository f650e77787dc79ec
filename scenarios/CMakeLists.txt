# The scenario sources: the simulation generator and the ETH/UCY and YAML readers, the only code that reads
# scenario files. The tools and the tests link it; the planners and the optimizer do not (nor yaml-cpp). It builds
# on the world model alone, without OMPL.
add_library(stplan_scenarios
    src/SimulationGenerator.cpp
    src/EthUcyReader.cpp
    src/YamlScenarioReader.cpp
    src/ScenarioCatalog.cpp
    src/Text.cpp
)
add_library(stplan::scenarios ALIAS stplan_scenarios)
set_target_properties(stplan_scenarios PROPERTIES EXPORT_NAME scenarios OUTPUT_NAME stplan_scenarios)
target_include_directories(stplan_scenarios PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(stplan_scenarios PUBLIC stplan::world PRIVATE yaml-cpp stplan_warnings)
