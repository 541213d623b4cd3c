# tests of the flight_controller module
fullact_add_test(test_flight_controller SOURCES test_flight_controller.cpp LIBS fullact_board_common
                 LABELS control)
fullact_add_test(test_flight_controller_heap SOURCES test_heap_free.cpp ../support/alloc_counter.cpp
                 LIBS fullact_board_common
                 LABELS control)
fullact_add_test(test_loop_timer SOURCES test_loop_timer.cpp MODULES flight_controller
                 LABELS control)
fullact_add_test(test_flight_controller_config SOURCES test_flight_controller_config.cpp
                 MODULES flight_controller LABELS control parameters)
