# What every layer shares (header-only but for the thread team, which the core compiles).
add_library(tumble_common INTERFACE)
target_include_directories(tumble_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# The case loader (lowest layer beside the log library).
add_library(tumble_case STATIC case/case_loader.cpp case/derived.cpp case/case_report.cpp)
target_include_directories(tumble_case PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tumble_case PUBLIC tomlplusplus::tomlplusplus Eigen3::Eigen tumble_version
                      PRIVATE tumble_warnings)


# The log library: the lowest layer, linked by sim/, analysis/ and render/.
add_library(tumble_log STATIC log/h5_handle.cpp log/log_writer.cpp log/log_reader.cpp log/xdmf.cpp log/checkpoint_file.cpp)
target_include_directories(tumble_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(tumble_log PUBLIC ${HDF5_C_LIBRARIES} PRIVATE tumble_warnings)

# The DEM core: contact laws, walls, neighbour list, heat, the time step and the run driver.
add_library(tumble_core STATIC core/pair_tables.cpp core/simulation.cpp core/insertion.cpp core/run.cpp core/checkpoint.cpp
            neighbor/neighbor_list.cpp common/thread_team.cpp)
target_include_directories(tumble_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tumble_core PUBLIC tumble_case tumble_log Threads::Threads PRIVATE tumble_warnings)
# AVX2 + FMA (x86-64-v3, 2013 and later): measured faster; -fno-math-errno lets sqrt stay inline.
target_compile_options(tumble_core PRIVATE -march=x86-64-v3 -fno-math-errno)

add_executable(tumble-sim main.cpp)
target_link_libraries(tumble-sim PRIVATE tumble_core CLI11::CLI11 tumble_warnings)
