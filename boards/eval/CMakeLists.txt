# fullact_eval: batch evaluation of the setpoint generators (and allocation ops) over JSON lines.
add_library(fullact_eval_core STATIC eval_keys.cpp eval_setpoint.cpp ops_allocation.cpp)
target_include_directories(fullact_eval_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fullact_eval_core PUBLIC fullact::fullact fullact_board_common nlohmann_json::nlohmann_json)
target_compile_options(fullact_eval_core PRIVATE ${FULLACT_WARNINGS})

add_executable(fullact_eval main.cpp)
target_link_libraries(fullact_eval PRIVATE fullact_eval_core)
target_compile_options(fullact_eval PRIVATE ${FULLACT_WARNINGS})
