# One folder per module, in the order the data flows through the loop (DESIGN.md section 1):
# position_control -> attitude_setpoint + thrust_setpoint -> attitude_control -> rate_control
# -> control_allocation; lateral_limit is shared by the generators and filled by the allocation;
# parameters feeds every module; flight_controller wires them together.
# Each folder's CMakeLists.txt adds its sources to the fullact target.
add_subdirectory(lateral_limit)
add_subdirectory(attitude_setpoint)
add_subdirectory(thrust_setpoint)
add_subdirectory(control_allocation)
add_subdirectory(position_control)
add_subdirectory(attitude_control)
add_subdirectory(rate_control)
add_subdirectory(parameters)
add_subdirectory(flight_controller)
