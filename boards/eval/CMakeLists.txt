# fullact_eval: batch evaluation of the setpoint generators (and allocation ops) over JSON lines.
file(GLOB FULLACT_EVAL_OPS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ops_*.cpp)
add_library(fullact_eval_core STATIC eval_setpoint.cpp ${FULLACT_EVAL_OPS})
target_include_directories(fullact_eval_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fullact_eval_core PUBLIC fullact::fullact nlohmann_json::nlohmann_json)
target_compile_options(fullact_eval_core PRIVATE ${FULLACT_WARNINGS})

add_executable(fullact_eval main.cpp)
target_link_libraries(fullact_eval PRIVATE fullact_eval_core)
target_compile_options(fullact_eval PRIVATE ${FULLACT_WARNINGS})
