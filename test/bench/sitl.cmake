if(TARGET fullact_sitl_runner)
  fullact_add_bench(sitl SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_sitl.cpp LIBS fullact_sitl_runner)
endif()
