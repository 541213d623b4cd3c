# The SITL runner: lockstep flight of a scenario (library, so closed-loop tests fly exactly what the
# executable flies; its rooms are listed in SitlRunner.hpp) and the fullact_sitl command.
add_library(fullact_sitl_runner STATIC
  ParameterLayers.cpp
  SitlVehicle.cpp
  Sequencer.cpp
  ModeInputs.cpp
  SampleBuilder.cpp
  RunWriter.cpp
  SitlRunner.cpp
  ReplayRecorder.cpp
  StopSignal.cpp)
target_include_directories(fullact_sitl_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fullact_sitl_runner PUBLIC fullact::fullact fullact_sim fullact_sitl_log
                      fullact_sitl_scenario fullact_board_common fullact_replay)
target_compile_options(fullact_sitl_runner PRIVATE ${FULLACT_WARNINGS})

add_executable(fullact_sitl main.cpp)
target_link_libraries(fullact_sitl PRIVATE fullact_sitl_runner fullact_sitl_mavlink CLI11::CLI11)
target_compile_options(fullact_sitl PRIVATE ${FULLACT_WARNINGS})
target_compile_definitions(fullact_sitl PRIVATE FULLACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
