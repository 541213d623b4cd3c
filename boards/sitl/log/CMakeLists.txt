# fullact_sitl_log: CSV + ULog flight logs and summary.json of SITL runs (host code).
add_library(fullact_sitl_log STATIC UlogWriter.cpp FlightLog.cpp Summary.cpp)
target_include_directories(fullact_sitl_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
find_package(Threads REQUIRED)
target_link_libraries(fullact_sitl_log PUBLIC nlohmann_json::nlohmann_json fullact_board_common
                      PRIVATE Threads::Threads)
target_compile_options(fullact_sitl_log PRIVATE ${FULLACT_WARNINGS})
target_compile_features(fullact_sitl_log PUBLIC cxx_std_17)
