# tests of the control_allocation module
fullact_add_test(test_attainable_thrust SOURCES test_attainable_thrust.cpp LIBS fullact_board_common LABELS allocation)
fullact_add_test(test_ca_geometry SOURCES test_geometry.cpp LIBS fullact_board_common LABELS allocation)
fullact_add_test(test_control_allocator SOURCES test_allocator.cpp LIBS fullact_board_common LABELS allocation)
# The solver's implementation header is private to the module (src/control_allocation).
fullact_add_test(test_simplex SOURCES test_simplex.cpp MODULES control_allocation LABELS allocation)
target_include_directories(test_simplex PRIVATE ${PROJECT_SOURCE_DIR}/src)
fullact_add_test(test_allocation_quality SOURCES test_allocation_quality.cpp LIBS fullact_board_common LABELS allocation)
if(FULLACT_BUILD_BOARDS)
  fullact_add_test(test_ops_allocation SOURCES test_ops_allocation.cpp LIBS fullact_eval_core
                   LABELS allocation)
endif()
fullact_add_test(test_actuator_effectiveness SOURCES test_actuator_effectiveness.cpp
                 MODULES control_allocation LIBS fullact_board_common LABELS allocation)
