# tests of the attitude_setpoint module
