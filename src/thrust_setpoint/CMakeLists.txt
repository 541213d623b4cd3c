# sources of the thrust_setpoint module
