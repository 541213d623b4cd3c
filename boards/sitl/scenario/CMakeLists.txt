# fullact_sitl_scenario: loading and validating SITL scenario files (YAML, docs/scenarios.md).
add_library(fullact_sitl_scenario STATIC Scenario.cpp)
target_include_directories(fullact_sitl_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fullact_sitl_scenario PUBLIC fullact::fullact PRIVATE yaml-cpp)
target_compile_options(fullact_sitl_scenario PRIVATE ${FULLACT_WARNINGS})
target_compile_features(fullact_sitl_scenario PUBLIC cxx_std_17)
