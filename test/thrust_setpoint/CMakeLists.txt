fullact_add_test(test_thrust_setpoint SOURCES test_thrust_setpoint.cpp)
fullact_add_test(test_setpoint_no_heap SOURCES test_setpoint_no_heap.cpp ../support/alloc_counter.cpp)
