target_sources(fullact PRIVATE FlightController.cpp)
