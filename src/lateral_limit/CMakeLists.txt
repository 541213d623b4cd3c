target_sources(fullact PRIVATE LateralThrustLimit.cpp)
