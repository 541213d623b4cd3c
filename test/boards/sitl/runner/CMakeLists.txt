fullact_add_test(test_sitl_scenarios SOURCES test_scenarios.cpp test_run_outcomes.cpp
                 LIBS fullact_sitl_runner LABELS closed_loop)
target_compile_definitions(test_sitl_scenarios PRIVATE FULLACT_SITL_BIN="$<TARGET_FILE:fullact_sitl>")
add_dependencies(test_sitl_scenarios fullact_sitl)

# The runner's rooms on their own: parameter layers and vehicle set-up, the sequencer, the sample
# builder.
fullact_add_test(test_sitl_runner_parts SOURCES test_setup.cpp test_sequencer.cpp
                 test_sample_builder.cpp LIBS fullact_sitl_runner LABELS sitl)

# Flight envelope protection, closed loop: guard, anti-windup, bounded push (docs/strategies.md).
fullact_add_test(test_sitl_envelope SOURCES test_envelope.cpp LIBS fullact_sitl_runner
                 LABELS closed_loop)
# Flights in the flight modes (mission, Position mode with sticks, offboard, failsafes).
fullact_add_test(test_sitl_modes SOURCES test_modes.cpp LIBS fullact_sitl_runner
                 LABELS closed_loop)
# Rotor failures on the paper hexarotor, detected and not (docs/control.md, "Rotor failures").
fullact_add_test(test_sitl_rotor_failure SOURCES test_rotor_failure.cpp LIBS fullact_sitl_runner
                 LABELS closed_loop)
