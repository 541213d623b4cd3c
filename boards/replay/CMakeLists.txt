# Flight replay (record format, reader, player): plain library code, built for the host (SITL
# recorder, host replay) and for the firmware image alike.
add_library(fullact_replay STATIC Replay.cpp)
target_include_directories(fullact_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fullact_replay PUBLIC fullact::fullact)
target_compile_options(fullact_replay PRIVATE ${FULLACT_LIBRARY_OPTIONS})
