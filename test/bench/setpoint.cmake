fullact_add_bench(setpoint SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_setpoint.cpp
                  LIBS fullact_board_common)
