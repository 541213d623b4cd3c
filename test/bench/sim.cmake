# SITL model throughput (boards/sitl/model): steps per second and simulated seconds per wall second.
if(TARGET fullact_sim)
  fullact_add_bench(sim SOURCES ${CMAKE_CURRENT_LIST_DIR}/sim_model.cpp LIBS fullact_sim)
endif()
