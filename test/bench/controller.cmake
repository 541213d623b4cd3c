# Benchmarks of the control cascade (position, attitude, rate control and the full FlightController).
fullact_add_bench(controller SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_controller.cpp
                  LIBS fullact_board_common)
target_include_directories(bench_controller PRIVATE ${PROJECT_SOURCE_DIR}/test)
