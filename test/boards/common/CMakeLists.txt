# tests of boards/common
add_subdirectory(mavlink)
