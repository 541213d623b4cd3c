# tests of the navigator module (mission store, mission progress, auto modes' targets)
fullact_add_test(test_navigator SOURCES test_navigator.cpp MODULES navigator LABELS control)
