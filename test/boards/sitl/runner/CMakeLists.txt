fullact_add_test(test_sitl_scenarios SOURCES test_scenarios.cpp LIBS fullact_sitl_runner
                 LABELS closed_loop)
target_compile_definitions(test_sitl_scenarios PRIVATE FULLACT_SITL_BIN="$<TARGET_FILE:fullact_sitl>")
add_dependencies(test_sitl_scenarios fullact_sitl)
