# tests of boards/common
fullact_add_test(test_host_io SOURCES test_host_io.cpp LIBS fullact_board_common LABELS parameters)
add_subdirectory(mavlink)
