# sources of the position_control module
