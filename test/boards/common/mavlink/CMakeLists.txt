# Tests of the MAVLink codec (boards/common/mavlink).
fullact_add_test(test_mavlink_codec SOURCES test_mavlink_codec.cpp LIBRARY fullact_mavlink
  LABELS mavlink)

# The parser is fuzzed, with the server behind it, by test/fuzz/fuzz_mavlink.cpp (docs/design.md,
# "Fuzzing").

# The codec's layouts against mavlink-mappings (npm, pinned), installed into the build tree by a
# ctest fixture as the ULog cross-check is; needs node, npm and the npm registry (`ctest -L node`).
find_program(FULLACT_NODE node)
find_program(FULLACT_NPM npm)
if(FULLACT_NODE AND FULLACT_NPM)
  set(mavlink_node_dir ${CMAKE_CURRENT_BINARY_DIR}/mavlink_node CACHE INTERNAL
      "node-mavlink install of the MAVLink tests")
  # The test scripts run from the install folder, so they find its node_modules.
  foreach(f package.json layout.test.js session.test.js)
    configure_file(node/${f} ${mavlink_node_dir}/${f} COPYONLY)
  endforeach()
  add_test(NAME mavlink_npm_install
    COMMAND ${FULLACT_NPM} install --no-audit --no-fund --no-package-lock --loglevel=error
    WORKING_DIRECTORY ${mavlink_node_dir})
  # (COST: started first, see test/CMakeLists.txt, "COST".)
  set_tests_properties(mavlink_npm_install PROPERTIES FIXTURES_SETUP mavlink_node
    LABELS "node;mavlink" TIMEOUT 600 COST 100)
  add_test(NAME mavlink_layout_vs_mappings
    COMMAND ${FULLACT_NODE} --test layout.test.js
    WORKING_DIRECTORY ${mavlink_node_dir})
  set_tests_properties(mavlink_layout_vs_mappings PROPERTIES FIXTURES_REQUIRED mavlink_node
    LABELS "node;mavlink" TIMEOUT 120
    ENVIRONMENT "FULLACT_MAVLINK_LAYOUT=$<TARGET_FILE:fullact_mavlink_layout>")
  # fullact_sitl --mavlink flown by node-mavlink as the ground station (docs/mavlink.md).
  if(FULLACT_BUILD_BOARDS)
    add_test(NAME mavlink_sitl_session
      COMMAND ${FULLACT_NODE} --test --test-concurrency=1
              session.test.js
      WORKING_DIRECTORY ${mavlink_node_dir})
    set_tests_properties(mavlink_sitl_session PROPERTIES FIXTURES_REQUIRED mavlink_node
      LABELS "node;mavlink;sitl" TIMEOUT 120 COST 90
      ENVIRONMENT "FULLACT_SITL=$<TARGET_FILE:fullact_sitl>;FULLACT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endif()
else()
  message(STATUS "node/npm not found: the MAVLink cross-checks against node-mavlink are not built")
endif()
