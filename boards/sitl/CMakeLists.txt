# board: sitl
add_subdirectory(log)
add_subdirectory(model)
add_subdirectory(scenario)
add_subdirectory(runner)
add_subdirectory(mavlink)
