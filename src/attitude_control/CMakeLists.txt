target_sources(fullact PRIVATE AttitudeControl.cpp)
