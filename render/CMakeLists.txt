add_executable(tumble-render main.cpp)
target_link_libraries(tumble-render PRIVATE tumble_case CLI11::CLI11 tumble_warnings)
