# Control allocation benchmarks (ns per allocation, start-up lateral limit table).
fullact_add_bench(allocation SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_allocation.cpp LIBS fullact_board_common)
target_include_directories(bench_allocation PRIVATE ${PROJECT_SOURCE_DIR}/test)
