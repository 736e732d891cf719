add_library(tumble_analysis STATIC info/log_info.cpp)
target_include_directories(tumble_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tumble_analysis PUBLIC tumble_log PRIVATE tumble_warnings)

add_executable(tumble-analyze main.cpp)
target_link_libraries(tumble-analyze PRIVATE tumble_analysis tumble_version CLI11::CLI11 tumble_warnings)
