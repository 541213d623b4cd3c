# tests of the rate_control module
