# Control allocation benchmarks (ns per allocation, start-up lateral limit table).
fullact_add_bench(allocation SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_allocation.cpp LIBS fullact_board_common)
