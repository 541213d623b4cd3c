# tests of the flight_controller module
fullact_add_test(test_flight_controller SOURCES test_flight_controller.cpp LIBS fullact_board_common
                 LABELS control)
fullact_add_test(test_flight_controller_heap SOURCES test_heap_free.cpp ../support/alloc_counter.cpp
                 LIBS fullact_board_common
                 LABELS control)
