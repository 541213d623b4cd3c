# tests of the parameters module
fullact_add_test(test_parameters SOURCES test_parameters.cpp test_params_text.cpp MODULES parameters
                 LABELS parameters)
if(TARGET fullact_board_common)
  fullact_add_test(test_param_file SOURCES test_param_file.cpp LIBS fullact_board_common
                   LABELS parameters)
endif()
