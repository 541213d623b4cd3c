# Tests of boards/sitl/log: ULog writer bytes, flight log CSV/ULog consistency, summary.json.
fullact_add_test(test_sitl_log SOURCES test_ulog_writer.cpp test_flight_log.cpp
  LIBS fullact_sitl_log LABELS sitl)

# Cross-check with an independent ULog parser (npm @foxglove/ulog 2.3.2). The package is installed
# into the build tree by a ctest fixture, never into the source tree; it needs node, npm and the npm
# registry. Run alone with `ctest -L node`.
find_program(FULLACT_NODE node)
find_program(FULLACT_NPM npm)
if(FULLACT_NODE AND FULLACT_NPM)
  set(ulog_node_dir ${CMAKE_CURRENT_BINARY_DIR}/ulog_node)
  configure_file(node/package.json ${ulog_node_dir}/package.json COPYONLY)
  configure_file(node/dump_ulog.js ${ulog_node_dir}/dump_ulog.js COPYONLY)
  add_test(NAME sitl_log_npm_install
    COMMAND ${FULLACT_NPM} install --no-audit --no-fund --no-package-lock --loglevel=error
    WORKING_DIRECTORY ${ulog_node_dir})
  # (COST: started first, see test/CMakeLists.txt, "COST".)
  set_tests_properties(sitl_log_npm_install PROPERTIES FIXTURES_SETUP sitl_ulog_node LABELS node
    TIMEOUT 600 COST 80)

  add_executable(test_sitl_log_node test_ulog_node.cpp)
  target_link_libraries(test_sitl_log_node PRIVATE fullact_sitl_log GTest::gtest GTest::gtest_main)
  target_compile_options(test_sitl_log_node PRIVATE ${FULLACT_WARNINGS})
  target_compile_definitions(test_sitl_log_node PRIVATE FULLACT_NODE_EXECUTABLE="${FULLACT_NODE}"
    FULLACT_ULOG_NODE_DIR="${ulog_node_dir}")
  if(TARGET fullact_sitl)
    target_compile_definitions(test_sitl_log_node PRIVATE FULLACT_SITL_BIN="$<TARGET_FILE:fullact_sitl>")
    add_dependencies(test_sitl_log_node fullact_sitl)
  endif()
  add_test(NAME sitl_log_ulog_foxglove COMMAND test_sitl_log_node)
  set_tests_properties(sitl_log_ulog_foxglove PROPERTIES FIXTURES_REQUIRED sitl_ulog_node
    LABELS node COST 40)
else()
  message(STATUS "node/npm not found: the @foxglove/ulog cross-check of the SITL ULog is not built")
endif()

# The plot script (boards/sitl/plot/plot_flight.py) on a synthetic log, with Debian's python3 and its
# numpy/matplotlib (not a virtualenv's python). Python's work: once, not again in the sanitizer build.
add_executable(write_synthetic_log write_synthetic_log.cpp)
target_link_libraries(write_synthetic_log PRIVATE fullact_sitl_log)
target_compile_options(write_synthetic_log PRIVATE ${FULLACT_WARNINGS})
find_program(FULLACT_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(FULLACT_SYSTEM_PYTHON)
  execute_process(COMMAND ${FULLACT_SYSTEM_PYTHON} -c "import numpy, matplotlib"
    RESULT_VARIABLE fullact_have_mpl OUTPUT_QUIET ERROR_QUIET)
endif()
if(FULLACT_SYSTEM_PYTHON AND fullact_have_mpl EQUAL 0)
  set(plot_work ${CMAKE_CURRENT_BINARY_DIR}/plot_test)
  add_test(NAME sitl_plot_synthetic_log COMMAND write_synthetic_log ${plot_work} 500)
  set_tests_properties(sitl_plot_synthetic_log PROPERTIES FIXTURES_SETUP sitl_plot_log
    LABELS "python;no_sanitize")
  add_test(NAME sitl_plot_flight
    COMMAND ${FULLACT_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_flight.py
            ${PROJECT_SOURCE_DIR}/boards/sitl/plot/plot_flight.py ${plot_work}/log.csv ${plot_work})
  set_tests_properties(sitl_plot_flight PROPERTIES FIXTURES_REQUIRED sitl_plot_log
    LABELS "python;no_sanitize" TIMEOUT 300 COST 70)
else()
  message(STATUS "/usr/bin/python3 with numpy and matplotlib not found: plot script test not built")
endif()
