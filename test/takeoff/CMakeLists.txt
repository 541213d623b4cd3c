fullact_add_test(test_takeoff SOURCES test_takeoff.cpp MODULES takeoff LABELS control)
