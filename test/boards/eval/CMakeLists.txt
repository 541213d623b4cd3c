fullact_add_test(test_eval SOURCES test_eval.cpp LIBS fullact_eval_core LABELS eval)
target_compile_definitions(test_eval PRIVATE FULLACT_EVAL_BIN="$<TARGET_FILE:fullact_eval>")
add_dependencies(test_eval fullact_eval)
