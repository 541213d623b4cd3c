# tests of the flight_controller module
