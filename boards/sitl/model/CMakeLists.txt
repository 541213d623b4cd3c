# fullact_sim: the SITL plant (rigid body, rotors, environment) in double precision. Its own library so
# the tests, the benchmark and the SITL runner link it; it does not depend on the flight library.
add_library(fullact_sim STATIC
  Vehicle.cpp
  Wind.cpp
  Simulator.cpp
  FromParameters.cpp)
add_library(fullact::sim ALIAS fullact_sim)
target_include_directories(fullact_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fullact_sim PUBLIC Eigen3::Eigen)
target_compile_features(fullact_sim PUBLIC cxx_std_17)
target_compile_options(fullact_sim PRIVATE ${FULLACT_WARNINGS})
