# board: common -- host-side helpers shared by the boards (parameter files, docs generator).
add_library(fullact_board_common STATIC param_file.cpp host_io.cpp)
add_library(fullact::board_common ALIAS fullact_board_common)
target_include_directories(fullact_board_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fullact_board_common PUBLIC fullact::fullact)
target_compile_options(fullact_board_common PRIVATE ${FULLACT_WARNINGS})

add_executable(fullact_param_docs param_docs_main.cpp)
target_link_libraries(fullact_param_docs PRIVATE fullact_board_common)
target_compile_options(fullact_param_docs PRIVATE ${FULLACT_WARNINGS})

# MAVLink 2 codec (boards/common/mavlink): firmware rules (no heap, no exceptions), so it is built
# with the library's warning set and can serve a firmware board as it serves the SITL.
add_library(fullact_mavlink STATIC mavlink/Codec.cpp)
add_library(fullact::mavlink ALIAS fullact_mavlink)
target_include_directories(fullact_mavlink PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/mavlink)
target_compile_options(fullact_mavlink PRIVATE ${FULLACT_LIBRARY_OPTIONS})
target_compile_features(fullact_mavlink PUBLIC cxx_std_17)

# Prints every message's layout as JSON (the node test compares it with mavlink-mappings).
add_executable(fullact_mavlink_layout mavlink/layout_main.cpp)
target_link_libraries(fullact_mavlink_layout PRIVATE fullact_mavlink)
target_compile_options(fullact_mavlink_layout PRIVATE ${FULLACT_WARNINGS})
