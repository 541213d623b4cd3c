# tests of the flight_tasks module (the flight modes' setpoints)
fullact_add_test(test_flight_tasks SOURCES test_flight_tasks.cpp MODULES flight_tasks LABELS control)
