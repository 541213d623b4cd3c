# tests of the flight_controller module
fullact_add_test(test_flight_controller SOURCES test_flight_controller.cpp LIBS fullact_board_common
                 LABELS control)

# The heap test flies a library built again from the same sources with Eigen's run-time heap guard
# compiled in: EIGEN_RUNTIME_NO_MALLOC only acts in code compiled with it. Eigen's assertions go to
# a handler that reports and aborts (support/eigen_heap_guard.hpp, force-included), since the
# release build's NDEBUG would compile assert() out. The binary links this copy alone (the boards'
# parameter file reader is compiled into it rather than linked with fullact_board_common, which
# would bring the ordinary library in as well).
file(GLOB_RECURSE FULLACT_LIBRARY_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
set(EIGEN_HEAP_GUARD ${PROJECT_SOURCE_DIR}/test/support/eigen_heap_guard.hpp)
add_library(fullact_eigen_no_malloc STATIC ${FULLACT_LIBRARY_SOURCES}
            ${PROJECT_SOURCE_DIR}/test/support/eigen_heap_guard.cpp)
target_include_directories(fullact_eigen_no_malloc PUBLIC ${PROJECT_SOURCE_DIR}/include
                           PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/test)
target_link_libraries(fullact_eigen_no_malloc PUBLIC Eigen3::Eigen)
target_compile_definitions(fullact_eigen_no_malloc PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(fullact_eigen_no_malloc PUBLIC -include ${EIGEN_HEAP_GUARD}
                       PRIVATE ${FULLACT_LIBRARY_OPTIONS})
# The same parameter table as the ordinary library (the board's parameters included).
get_target_property(board_param_defs fullact_parameters INTERFACE_COMPILE_DEFINITIONS)
get_target_property(board_param_dirs fullact_parameters INTERFACE_INCLUDE_DIRECTORIES)
if(board_param_defs)
  target_compile_definitions(fullact_eigen_no_malloc PUBLIC ${board_param_defs})
endif()
target_include_directories(fullact_eigen_no_malloc PUBLIC ${board_param_dirs})
fullact_add_test(test_flight_controller_heap LIBRARY fullact_eigen_no_malloc
                 SOURCES test_heap_free.cpp ../support/alloc_counter.cpp
                         ${PROJECT_SOURCE_DIR}/boards/common/param_file.cpp
                         ${PROJECT_SOURCE_DIR}/boards/common/host_io.cpp
                 LABELS control)
target_include_directories(test_flight_controller_heap PRIVATE ${PROJECT_SOURCE_DIR}/boards/common)
fullact_add_test(test_loop_timer SOURCES test_loop_timer.cpp MODULES flight_controller
                 LABELS control)
fullact_add_test(test_flight_controller_config SOURCES test_flight_controller_config.cpp
                 MODULES flight_controller LABELS control parameters)
fullact_add_test(test_rotor_failure SOURCES test_rotor_failure.cpp LIBS fullact_board_common
                 LABELS control allocation)
