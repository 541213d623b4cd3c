# sources of the attitude_control module
