find_package(GTest REQUIRED)
include(GoogleTest)

# The compile options every test file gets (fullact_add_test), and the precompiled header they
# share: GoogleTest, Eigen's Geometry (through the library's common maths) and the standard headers
# the tests use are about 3 s of front end per test file, parsed once here instead. One PCH serves
# every test of the build (REUSE_FROM), so its flags must be the tests' flags; the checked copy's
# tests (force-included heap guard, -mfma) keep their own front end.
function(fullact_test_options target)
  target_link_libraries(${target} PRIVATE GTest::gtest)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/test)
  # A test's own code is parsing-bound (GoogleTest, Eigen) and fast enough at -O1; the library it
  # tests keeps the build's -O3. About a quarter less compile time per test file.
  target_compile_options(${target} PRIVATE ${FULLACT_WARNINGS} $<$<CONFIG:Release>:-O1>)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    # GoogleTest's TYPED_TEST_SUITE(Name, Types) leaves its variadic argument empty.
    target_compile_options(${target} PRIVATE -Wno-gnu-zero-variadic-macro-arguments)
  endif()
  target_compile_definitions(${target} PRIVATE FULLACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

add_library(fullact_test_pch OBJECT support/test_pch.cpp)
target_link_libraries(fullact_test_pch PRIVATE fullact_common)
fullact_test_options(fullact_test_pch)
target_precompile_headers(fullact_test_pch PRIVATE
  <gtest/gtest.h> <algorithm> <array> <cmath> <cstdint> <cstdio> <cstdlib> <cstring> <fstream>
  <limits> <random> <sstream> <string> <vector> "${PROJECT_SOURCE_DIR}/include/fullact/common/math.hpp")

# fullact_add_test(<name> SOURCES ... [MODULES ...] [LIBRARY <target>] [LIBS ...] [LABELS ...]): one
# gtest executable, its tests registered with ctest individually so failures name the case. A
# module's test links only that module (MODULES), so it also proves the module builds with its
# declared dependencies; without MODULES it links the whole library, or LIBRARY instead (a test-only
# build of it).
function(fullact_add_test name)
  cmake_parse_arguments(T "" "LIBRARY" "SOURCES;MODULES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  set(modules fullact::fullact)
  if(T_MODULES)
    list(TRANSFORM T_MODULES PREPEND "fullact::" OUTPUT_VARIABLE modules)
  elseif(T_LIBRARY)
    set(modules ${T_LIBRARY})
  endif()
  target_link_libraries(${name} PRIVATE ${modules} GTest::gtest GTest::gtest_main ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  fullact_test_options(${name})
  if(NOT T_LIBRARY STREQUAL "fullact_checked")
    target_precompile_headers(${name} REUSE_FROM fullact_test_pch)
  endif()
  # Discovered when ctest runs, not at link time: a build never runs a test binary.
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "${T_LABELS}")
endfunction()

# The checked copy of the library: the same sources built again for the checks that only compile
# flags can make, linked by the tests that need them (not in the sanitizer build, which checks
# memory instead):
# - Eigen's run-time heap guard (EIGEN_RUNTIME_NO_MALLOC acts only in code compiled with it), with
#   Eigen's assertions sent to a handler that reports and aborts (support/eigen_heap_guard.hpp,
#   force-included), since NDEBUG would compile assert() out: test_flight_controller_heap;
# - fused multiply-add contraction everywhere (-mfma -ffp-contract=fast) where the CPU has FMA, as
#   GCC contracts on ARM: the firmware replay's FirmwareReplay.HostFmaAgreesWithHost.
if(NOT FULLACT_SANITIZE)
  file(GLOB_RECURSE checked_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
  add_library(fullact_checked STATIC ${checked_sources} support/eigen_heap_guard.cpp)
  target_include_directories(fullact_checked PUBLIC ${PROJECT_SOURCE_DIR}/include
                             PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fullact_checked PUBLIC Eigen3::Eigen)
  target_compile_definitions(fullact_checked PUBLIC EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(fullact_checked
                         PUBLIC -include ${CMAKE_CURRENT_SOURCE_DIR}/support/eigen_heap_guard.hpp
                         PRIVATE ${FULLACT_LIBRARY_OPTIONS})
  file(READ /proc/cpuinfo cpuinfo LIMIT 20000)
  set(FULLACT_CHECKED_FMA OFF)
  if(cpuinfo MATCHES "flags[^\n]* fma[ \n]" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    set(FULLACT_CHECKED_FMA ON)
    # PUBLIC: -mfma brings AVX, which changes Eigen's alignment, so every translation unit that
    # shares the library's types must be compiled with it too.
    target_compile_options(fullact_checked PUBLIC -mfma -ffp-contract=fast)
  endif()
  # The same parameter table as the ordinary library (the board's parameters included).
  get_target_property(board_param_defs fullact_parameters INTERFACE_COMPILE_DEFINITIONS)
  get_target_property(board_param_dirs fullact_parameters INTERFACE_INCLUDE_DIRECTORIES)
  if(board_param_defs)
    target_compile_definitions(fullact_checked PUBLIC ${board_param_defs})
  endif()
  target_include_directories(fullact_checked PUBLIC ${board_param_dirs})
  # Compiled as unity batches (several sources in one translation unit): at -O3 with -mfma the
  # copy spent most of its time instantiating and optimizing the same Eigen code once per file, and
  # batches of 8 take about 100 s of CPU instead of 260. (Files that cannot share a batch: the end of
  # the top-level CMakeLists.txt.)
  set_target_properties(fullact_checked PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()

add_subdirectory(lateral_limit)
add_subdirectory(attitude_setpoint)
add_subdirectory(thrust_setpoint)
add_subdirectory(control_allocation)
add_subdirectory(position_control)
add_subdirectory(attitude_control)
add_subdirectory(rate_control)
add_subdirectory(parameters)
add_subdirectory(takeoff)
add_subdirectory(land_detector)
add_subdirectory(failure_detector)
add_subdirectory(failure_flight)
add_subdirectory(derivative_estimator)
add_subdirectory(motion_planning)
add_subdirectory(navigator)
add_subdirectory(flight_tasks)
add_subdirectory(commander)
add_subdirectory(layering)
add_subdirectory(flight_controller)
if(FULLACT_BUILD_BOARDS)
  add_subdirectory(boards)
  add_subdirectory(firmware)
  add_subdirectory(fuzz)
endif()
if(FULLACT_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The exported CMake package works for a downstream project (find_package(fullact)). Not under the
# sanitizers: the downstream build does not link their runtimes.
add_test(NAME install_downstream_find_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/downstream
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_downstream
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_downstream.cmake)
set_tests_properties(install_downstream_find_package PROPERTIES LABELS "install;no_sanitize" TIMEOUT 300
                     COST 50)

# COST (here and at the node, plot and fuzz tests): ctest -j starts the tests of highest cost first,
# and a fresh clone has no timing history, so without it the longest tests and the ones that wait
# (npm's downloads, the paced MAVLink session) would start last, in the order they are declared, and
# finish the run on one core.

# Every C++ file follows .clang-format (`make format` applies it). Once: the sanitizer build would
# only run clang-format again.
add_test(NAME format_check
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_format.cmake)
set_tests_properties(format_check PROPERTIES LABELS "format;no_sanitize")
