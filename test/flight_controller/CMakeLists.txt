# tests of the flight_controller module
fullact_add_test(test_flight_controller SOURCES test_flight_controller.cpp LIBS fullact_board_common
                 LABELS control)

# The heap test flies the checked copy of the library (test/CMakeLists.txt, fullact_checked): it
# has Eigen's run-time heap guard compiled in. The binary links that copy alone (the boards'
# parameter file reader is compiled into it rather than linked with fullact_board_common, which
# would bring the ordinary library in as well). Not in the sanitizer build (label no_sanitize).
if(TARGET fullact_checked)
  fullact_add_test(test_flight_controller_heap LIBRARY fullact_checked
                   SOURCES test_heap_free.cpp ../support/alloc_counter.cpp
                           ${PROJECT_SOURCE_DIR}/boards/common/param_file.cpp
                           ${PROJECT_SOURCE_DIR}/boards/common/host_io.cpp
                   LABELS control no_sanitize)
  target_include_directories(test_flight_controller_heap PRIVATE ${PROJECT_SOURCE_DIR}/boards/common)
endif()
fullact_add_test(test_loop_timer SOURCES test_loop_timer.cpp MODULES flight_controller
                 LABELS control)
fullact_add_test(test_flight_controller_config SOURCES test_flight_controller_config.cpp
                 MODULES flight_controller LABELS control parameters)
fullact_add_test(test_rotor_failure SOURCES test_rotor_failure.cpp LIBS fullact_board_common
                 LABELS control allocation)
