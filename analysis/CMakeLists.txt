add_library(tumble_analysis STATIC info/log_info.cpp common_parse.cpp grid/control_volumes.cpp
            populations/population_rules.cpp indices/segregation_indices.cpp pipeline/analyze_logs.cpp
            exposure/bead_stats.cpp profiles/radial_profile.cpp maps/field_map.cpp pipeline/bead_analyses.cpp)
target_include_directories(tumble_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tumble_analysis PUBLIC tumble_log tumble_version PRIVATE tumble_warnings)

add_library(tumble_plots STATIC plot/paper_figures.cpp plot/bead_figures.cpp report/run_report.cpp)
target_link_libraries(tumble_plots PUBLIC tumble_analysis tumble_graphics PRIVATE tumble_warnings)

add_executable(tumble-analyze main.cpp)
target_link_libraries(tumble-analyze PRIVATE tumble_plots CLI11::CLI11 tumble_warnings)
vtk_module_autoinit(TARGETS tumble_plots tumble-analyze MODULES ${VTK_LIBRARIES})
