# Fuzz harnesses (docs/design.md, "Fuzzing"). Each harness is one LLVMFuzzerTestOneInput file and
# one line here:
#   fullact_add_fuzzer(<name> SOURCE <file> LIBS <targets to link> COVERS <our targets to instrument>
#                      SEEDS <files or folders>)
# Every build replays test/fuzz/regressions/<name>/ and the seeds through the harness (ctest
# fuzz_replay_<name>, gcc's build included). The clang sanitizer build (make test-asan) also builds
# the libFuzzer binary fuzz_<name> and runs it from the seeds for FULLACT_FUZZ_SECONDS (30 s
# default; `make fuzz` sets it longer) as ctest fuzz_smoke_<name>, label "fuzz". An input that
# breaks an invariant is written to build/asan/test/fuzz/<name>/ (crash-*): put it in
# test/fuzz/regressions/<name>/ with the fix.
include(CheckCXXSourceCompiles)

set(FULLACT_FUZZ OFF)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND FULLACT_SANITIZE)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  check_cxx_source_compiles([[
    #include <cstddef>
    #include <cstdint>
    extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }
  ]] FULLACT_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  if(FULLACT_HAVE_LIBFUZZER)
    set(FULLACT_FUZZ ON)
  else()
    message(WARNING "clang without libFuzzer (Debian: libclang-rt-dev, `make deps`): fuzz smoke runs skipped")
  endif()
endif()

add_library(fullact_fuzz_replay OBJECT replay_main.cpp)
target_compile_options(fullact_fuzz_replay PRIVATE ${FULLACT_WARNINGS})

function(fullact_add_fuzzer name)
  cmake_parse_arguments(F "" "SOURCE" "LIBS;COVERS;SEEDS" ${ARGN})
  set(inputs)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  foreach(seed ${F_SEEDS})
    list(APPEND inputs ${PROJECT_SOURCE_DIR}/${seed})
  endforeach()

  add_executable(fuzz_replay_${name} ${F_SOURCE} $<TARGET_OBJECTS:fullact_fuzz_replay>)
  target_link_libraries(fuzz_replay_${name} PRIVATE ${F_LIBS})
  target_include_directories(fuzz_replay_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(fuzz_replay_${name} PRIVATE ${FULLACT_WARNINGS})
  target_compile_definitions(fuzz_replay_${name} PRIVATE FULLACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # From the source folder: seeds name shipped files (airframes) relative to it.
  add_test(NAME fuzz_replay_${name} COMMAND fuzz_replay_${name} ${inputs}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS "fuzz_replay")

  if(NOT FULLACT_FUZZ)
    return()
  endif()
  foreach(lib ${F_COVERS})
    # Coverage feedback for libFuzzer in our own code (the sanitizer runtime provides the hooks for
    # every other binary these libraries link into).
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
  add_executable(fuzz_${name} ${F_SOURCE})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(fuzz_${name} PRIVATE ${FULLACT_WARNINGS} -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE FULLACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(work ${CMAKE_CURRENT_BINARY_DIR}/${name})
  add_test(NAME fuzz_smoke_${name}
           COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:fuzz_${name}> -DWORK=${work}
                   "-DINPUTS=${inputs}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(fuzz_smoke_${name} PROPERTIES LABELS "fuzz" COST 60)
endfunction()

fullact_add_fuzzer(scenario SOURCE fuzz_scenario.cpp LIBS fullact_sitl_runner
                   COVERS fullact_sitl_scenario fullact_board_common fullact_parameters
                   SEEDS boards/sitl/scenarios)
fullact_add_fuzzer(params SOURCE fuzz_params.cpp LIBS fullact_board_common
                   COVERS fullact_board_common fullact_parameters SEEDS boards/airframes)
fullact_add_fuzzer(eval SOURCE fuzz_eval.cpp LIBS fullact_eval_core
                   COVERS fullact_eval_core fullact_board_common SEEDS test/fuzz/seeds/eval)
fullact_add_fuzzer(mavlink SOURCE fuzz_mavlink.cpp LIBS fullact_sitl_mavlink
                   COVERS fullact_mavlink fullact_sitl_mavlink SEEDS test/fuzz/seeds/mavlink)
# The MAVLink seeds are written by make_mavlink_seeds (sessions built with the codec); the test
# fails when the committed ones are not what it writes (run it into test/fuzz/seeds/mavlink).
add_executable(make_mavlink_seeds make_mavlink_seeds.cpp)
target_link_libraries(make_mavlink_seeds PRIVATE fullact_mavlink)
target_compile_options(make_mavlink_seeds PRIVATE ${FULLACT_WARNINGS})
add_test(NAME fuzz_seeds_mavlink_current
         COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:make_mavlink_seeds>
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/mavlink_seeds
                 -DCOMMITTED=${CMAKE_CURRENT_SOURCE_DIR}/seeds/mavlink
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_seeds.cmake)
set_tests_properties(fuzz_seeds_mavlink_current PROPERTIES LABELS "fuzz_replay")
