# sources of the control_allocation module
