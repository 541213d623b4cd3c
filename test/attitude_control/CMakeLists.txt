# tests of the attitude_control module
