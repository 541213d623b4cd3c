# sources of the flight_controller module
