target_sources(fullact PRIVATE Parameters.cpp)
