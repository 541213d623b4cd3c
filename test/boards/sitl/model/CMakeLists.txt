# tests of the SITL model (boards/sitl/model)
fullact_add_test(sitl_model_test
  SOURCES test_dynamics.cpp test_contact.cpp test_environment.cpp test_parameters.cpp
  LIBS fullact_sim fullact_board_common
  LABELS sitl)
