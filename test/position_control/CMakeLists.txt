# tests of the position_control module
