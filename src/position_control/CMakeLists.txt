target_sources(fullact PRIVATE PositionControl.cpp)
