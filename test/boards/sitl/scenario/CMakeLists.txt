# Tests of boards/sitl/scenario: the YAML scenario loader and the shipped scenario files.
fullact_add_test(test_sitl_scenario SOURCES test_scenario.cpp test_schema.cpp LIBS fullact_sitl_scenario LABELS sitl)
