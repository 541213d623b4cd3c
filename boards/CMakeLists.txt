# Host boards: programs that run the library on a computer. common/ holds host-side helpers shared by
# the boards (file I/O for parameters and airframes; added from the top level, the tests use it),
# eval/ the batch evaluation tool, sitl/ the simulator target.
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
add_subdirectory(eval)
add_subdirectory(sitl)
