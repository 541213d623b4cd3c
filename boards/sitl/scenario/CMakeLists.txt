# fullact_sitl_scenario: loading and validating SITL scenario files (YAML, docs/scenarios.md), with
# the schema table every key's checks and documentation come from.
add_library(fullact_sitl_scenario STATIC Scenario.cpp ScenarioSchema.cpp)
target_include_directories(fullact_sitl_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fullact_sitl_scenario PUBLIC fullact::fullact fullact_board_common PRIVATE yaml-cpp)
target_compile_options(fullact_sitl_scenario PRIVATE ${FULLACT_WARNINGS})
target_compile_features(fullact_sitl_scenario PUBLIC cxx_std_17)

# Regenerates docs/scenarios.md's key reference: fullact_scenario_docs docs/scenarios.md
add_executable(fullact_scenario_docs scenario_docs_main.cpp)
target_link_libraries(fullact_scenario_docs PRIVATE fullact_sitl_scenario)
target_compile_options(fullact_scenario_docs PRIVATE ${FULLACT_WARNINGS})
