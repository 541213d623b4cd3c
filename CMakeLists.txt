cmake_minimum_required(VERSION 3.22)
project(fullact VERSION 0.1.0 LANGUAGES CXX)

# FullAct: fully-actuated multirotor control modules for PX4-style autopilots.
# The library (src/, include/) is firmware code; boards/ holds host targets (SITL, eval tool).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Cross-compiled (cmake/toolchain-arm-none-eabi.cmake): the library and the firmware board only;
# the host boards, tests and benchmarks need a host.
if(CMAKE_CROSSCOMPILING)
  set(FULLACT_BUILD_TESTS OFF)
  set(FULLACT_BUILD_BENCH OFF)
  set(FULLACT_BUILD_BOARDS OFF)
endif()
option(FULLACT_BUILD_TESTS "Build the unit and closed-loop tests" ON)
option(FULLACT_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(FULLACT_BUILD_BOARDS "Build the host boards (SITL, fullact_eval)" ON)
option(FULLACT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FULLACT_WERROR "Treat warnings as errors" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

set(FULLACT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Wunused)
if(FULLACT_WERROR)
  list(APPEND FULLACT_WARNINGS -Werror)
endif()

if(FULLACT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- the library ------------------------------------------------------------------------------
# One static library per module (src/<module>, include/fullact/<module>), each linking only the
# modules it really uses, as PX4's px4_add_library; `fullact` is the umbrella that links them all.
# A board may add its own parameter definitions to the one parameter table (PX4 builds a table per
# board); the SITL's plant parameters live with the SITL board.
set(FULLACT_BOARD_PARAM_DIR "" CACHE PATH "Folder with the board's parameter .def file")
set(FULLACT_BOARD_PARAM_FILE "" CACHE STRING "Board parameter .def file name inside that folder")
if(FULLACT_BUILD_BOARDS AND NOT FULLACT_BOARD_PARAM_FILE)
  set(FULLACT_BOARD_PARAM_DIR ${CMAKE_CURRENT_SOURCE_DIR}/boards/sitl/params)
  set(FULLACT_BOARD_PARAM_FILE sih.def)
endif()
# Firmware rules: float maths must not silently promote to double, no exceptions or RTTI needed.
# PX4-Matrix's warning set on top: implicit narrowing, sign changes and C casts are errors in
# firmware code.
set(FULLACT_LIBRARY_OPTIONS ${FULLACT_WARNINGS} -Wdouble-promotion -Wconversion -Wsign-conversion
    -Wold-style-cast -Wcast-qual -Wswitch-default -fno-exceptions -fno-rtti)
add_subdirectory(src)
add_library(fullact INTERFACE)
add_library(fullact::fullact ALIAS fullact)
target_link_libraries(fullact INTERFACE ${FULLACT_MODULES})

# The flight replay format and player: host boards and the firmware image share it.
add_subdirectory(boards/replay)
if(CMAKE_CROSSCOMPILING)
  add_subdirectory(boards/qemu/mps2-an386)
  return()  # (nothing below is for a bare-metal target)
endif()

# ---- host boards ----------------------------------------------------------------------------------
# boards/common (parameter files on a host) needs nothing but the library; the tests use it too.
add_subdirectory(boards/common)
if(FULLACT_BUILD_BOARDS)
  add_subdirectory(boards)
endif()

# ---- tests and benchmarks ---------------------------------------------------------------------
if(FULLACT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()

# ---- unity builds ---------------------------------------------------------------------------------
# The checked copy (test/CMakeLists.txt) and the sanitizer build (`make test-asan`, which configures
# with -DCMAKE_UNITY_BUILD=ON) compile several sources as one translation unit, which saves the
# headers' and Eigen's instantiations per file; the release build and the firmware image compile
# each file alone, so each file still builds by itself and benchmarks measure the ordinary build.
# Files whose file-local names (anonymous namespace) meet another file's in one unity file are
# compiled alone, for the targets where they meet:
function(fullact_unity_alone)
  cmake_parse_arguments(U "" "" "TARGETS;SOURCES" ${ARGN})
  list(TRANSFORM U_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/)
  foreach(t ${U_TARGETS})
    if(TARGET ${t})
      set_source_files_properties(${U_SOURCES} TARGET_DIRECTORY ${t}
                                  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
    endif()
  endforeach()
endfunction()
fullact_unity_alone(TARGETS fullact_control_allocation fullact_checked
                    SOURCES src/control_allocation/ZeroTorqueThrust.cpp)
fullact_unity_alone(TARGETS fullact_eval_core SOURCES boards/eval/ops_allocation.cpp)
fullact_unity_alone(TARGETS fullact_sim SOURCES boards/sitl/model/Simulator.cpp)
fullact_unity_alone(TARGETS test_sitl_scenario SOURCES test/boards/sitl/scenario/test_schema.cpp)
fullact_unity_alone(TARGETS test_sitl_scenarios SOURCES test/boards/sitl/runner/test_run_outcomes.cpp)

# ---- install and package export ---------------------------------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS fullact ${FULLACT_MODULES} EXPORT fullactTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/fullact DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(FULLACT_BOARD_PARAM_FILE)
  install(FILES ${FULLACT_BOARD_PARAM_DIR}/${FULLACT_BOARD_PARAM_FILE}
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fullact/board)
endif()
install(EXPORT fullactTargets NAMESPACE fullact:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fullact)
configure_package_config_file(cmake/fullactConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/fullactConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fullact)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fullactConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fullactConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/fullactConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fullact)
