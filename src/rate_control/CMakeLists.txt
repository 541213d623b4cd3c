target_sources(fullact PRIVATE RateControl.cpp)
