# Runs one libFuzzer binary from its inputs for FULLACT_FUZZ_SECONDS (environment; 30 s default),
# into a fresh corpus folder under WORK (the seeds in the tree are only read). Fails on any input
# that breaks an invariant, crashes, leaks, times out (10 s) or runs out of memory (2 GB).
set(seconds 30)
if(DEFINED ENV{FULLACT_FUZZ_SECONDS})
  set(seconds $ENV{FULLACT_FUZZ_SECONDS})
endif()
file(REMOVE_RECURSE ${WORK}/corpus)
file(MAKE_DIRECTORY ${WORK}/corpus)
set(dirs)
foreach(input ${INPUTS})
  if(IS_DIRECTORY ${input})
    list(APPEND dirs ${input})
  endif()
endforeach()
execute_process(
  COMMAND ${FUZZER} -max_total_time=${seconds} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
          -artifact_prefix=${WORK}/ ${WORK}/corpus ${dirs}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fuzzer ${FUZZER} failed (${rc}); the input is in ${WORK}/")
endif()
