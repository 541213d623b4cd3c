# board: common -- host-side helpers shared by the boards (parameter files, docs generator).
add_library(fullact_board_common STATIC param_file.cpp host_io.cpp)
add_library(fullact::board_common ALIAS fullact_board_common)
target_include_directories(fullact_board_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fullact_board_common PUBLIC fullact::fullact)
target_compile_options(fullact_board_common PRIVATE ${FULLACT_WARNINGS})

add_executable(fullact_param_docs param_docs_main.cpp)
target_link_libraries(fullact_param_docs PRIVATE fullact_board_common)
target_compile_options(fullact_param_docs PRIVATE ${FULLACT_WARNINGS})
