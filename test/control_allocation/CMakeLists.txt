# tests of the control_allocation module
