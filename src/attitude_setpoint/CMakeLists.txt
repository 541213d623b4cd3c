# sources of the attitude_setpoint module
