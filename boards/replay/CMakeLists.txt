# Flight replay (record format, reader, player): plain library code, built for the host (SITL
# recorder, host replay) and for the firmware image alike.
add_library(fullact_replay STATIC Replay.cpp)
target_include_directories(fullact_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fullact_replay PUBLIC fullact::fullact)
target_compile_options(fullact_replay PRIVATE ${FULLACT_LIBRARY_OPTIONS})
if(NOT CMAKE_CROSSCOMPILING)
  add_executable(fullact_replay_host host_replay.cpp)
  target_link_libraries(fullact_replay_host PRIVATE fullact_replay)
  target_compile_options(fullact_replay_host PRIVATE ${FULLACT_WARNINGS})
endif()
