fullact_add_test(test_attitude_control SOURCES test_attitude_control.cpp MODULES attitude_control
                 LABELS control)
