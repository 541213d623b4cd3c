# tests of the position_control module
fullact_add_test(test_position_control SOURCES test_position_control.cpp MODULES position_control
                 LABELS control)
