# The SITL's MAVLink link (fullact_sitl --mavlink): UDP links, the vehicle-side protocol server, the
# adapter to the flight controller's modes and the open-ended session. Host code over the codec of
# boards/common/mavlink.
add_library(fullact_sitl_mavlink STATIC UdpLink.cpp VehicleLink.cpp MavlinkServer.cpp
  MavlinkSession.cpp)
target_include_directories(fullact_sitl_mavlink PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fullact_sitl_mavlink PUBLIC fullact_sitl_runner fullact_mavlink)
target_compile_options(fullact_sitl_mavlink PRIVATE ${FULLACT_WARNINGS})
