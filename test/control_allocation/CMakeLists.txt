# tests of the control_allocation module
fullact_add_test(test_attainable_thrust SOURCES test_attainable_thrust.cpp LABELS allocation)
fullact_add_test(test_ca_geometry SOURCES test_geometry.cpp LABELS allocation)
fullact_add_test(test_control_allocator SOURCES test_allocator.cpp LABELS allocation)
fullact_add_test(test_allocation_quality SOURCES test_allocation_quality.cpp LABELS allocation)
if(TARGET fullact_eval_core)
  fullact_add_test(test_ops_allocation SOURCES test_ops_allocation.cpp LIBS fullact_eval_core
                   LABELS allocation)
endif()
