fullact_add_test(test_commander SOURCES test_commander.cpp MODULES commander LABELS control)
