# The analysis layers, one library per folder (tumble_folder_library, top CMakeLists.txt). Of
# sim/ they use the log library and common only: the drum, the species and the case come from the log.
tumble_folder_library(tumble_options options SOURCES options/common_parse.cpp LINKS tumble_common)
tumble_folder_library(tumble_grid grid SOURCES grid/control_volumes.cpp LINKS tumble_options tumble_log tumble_common)
tumble_folder_library(tumble_populations populations SOURCES populations/population_rules.cpp
                      LINKS tumble_options tumble_log tumble_common)
tumble_folder_library(tumble_indices indices SOURCES indices/segregation_indices.cpp)
tumble_folder_library(tumble_exposure exposure SOURCES exposure/bead_stats.cpp LINKS tumble_indices tumble_options tumble_log)
tumble_folder_library(tumble_profiles profiles SOURCES profiles/radial_profile.cpp)
tumble_folder_library(tumble_maps maps SOURCES maps/field_map.cpp)
tumble_folder_library(tumble_pipeline pipeline SOURCES pipeline/analyze_logs.cpp pipeline/bead_analyses.cpp pipeline/heat_variant_tables.cpp
                      LINKS tumble_exposure tumble_grid tumble_indices tumble_log tumble_maps tumble_options tumble_populations
                            tumble_profiles tumble_common tumble_version)
tumble_folder_library(tumble_info info SOURCES info/log_info.cpp LINKS tumble_log)
# Figures and the report draw with the graphics library (render/graphics).
tumble_folder_library(tumble_plots plot SOURCES plot/paper_figures.cpp plot/bead_figures.cpp
                      LINKS tumble_pipeline tumble_graphics tumble_common)
tumble_folder_library(tumble_report report SOURCES report/run_report.cpp
                      LINKS tumble_plots tumble_pipeline tumble_log tumble_options tumble_common tumble_version)

# The analysis layer as a whole, for the tests.
add_library(tumble_analysis INTERFACE)
target_link_libraries(tumble_analysis INTERFACE tumble_pipeline tumble_info)

add_executable(tumble-analyze main.cpp)
target_link_libraries(tumble-analyze PRIVATE tumble_report tumble_plots tumble_info tumble_pipeline CLI11::CLI11 tumble_warnings)
vtk_module_autoinit(TARGETS tumble_plots tumble_report tumble-analyze MODULES ${VTK_LIBRARIES})
