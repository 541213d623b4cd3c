find_package(benchmark REQUIRED)
# fullact_add_bench(<name> SOURCES ... [LIBS ...]): a Google Benchmark executable bench_<name>.
function(fullact_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(bench_${name} ${B_SOURCES})
  target_link_libraries(bench_${name} PRIVATE fullact::fullact benchmark::benchmark benchmark::benchmark_main ${B_LIBS})
  target_compile_options(bench_${name} PRIVATE ${FULLACT_WARNINGS})
  target_compile_definitions(bench_${name} PRIVATE FULLACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

# Each topic's benchmarks live in their own <topic>.cmake beside this file.
file(GLOB FULLACT_BENCH_TOPICS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(topic ${FULLACT_BENCH_TOPICS})
  include(${topic})
endforeach()
