# sources of the rate_control module
