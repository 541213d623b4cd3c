# The failure flight module and the zero-torque thrust LP it uses (docs/control.md, "Rotor failures").
fullact_add_test(test_failure_flight SOURCES test_failure_flight.cpp MODULES failure_flight
                 LIBS fullact_board_common LABELS control)
