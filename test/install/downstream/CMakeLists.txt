# A downstream project, as a user writes one: finds the installed package and links the library.
cmake_minimum_required(VERSION 3.22)
project(fullact_downstream LANGUAGES CXX)
find_package(fullact 0.1 REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE fullact::fullact)
