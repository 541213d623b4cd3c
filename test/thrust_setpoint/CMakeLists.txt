# tests of the thrust_setpoint module
