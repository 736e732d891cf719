# The analysis layers, one library per folder (tumble_folder_library, top CMakeLists.txt). Of
# sim/ they use the log library, what a reader selects (sim/selection), the lowest physics
# (sim/physics: the conductance laws, the thermal model the log records) and common: the drum, the
# species and the heat come from the log, never from the case (tests/layers/ checks it).
tumble_folder_library(tumble_table table SOURCES table/result_table.cpp LINKS tumble_common)
tumble_folder_library(tumble_grid grid SOURCES grid/control_volumes.cpp LINKS tumble_selection tumble_log tumble_common)
tumble_folder_library(tumble_indices indices SOURCES indices/segregation_indices.cpp indices/position_response.cpp)
tumble_folder_library(tumble_exposure exposure SOURCES exposure/bead_stats.cpp LINKS tumble_indices tumble_selection tumble_log)
tumble_folder_library(tumble_profiles profiles SOURCES profiles/radial_profile.cpp)
tumble_folder_library(tumble_maps maps SOURCES maps/field_map.cpp)
tumble_folder_library(tumble_pipeline pipeline SOURCES pipeline/frame_loop.cpp pipeline/analyze_logs.cpp pipeline/bead_analyses.cpp pipeline/heat_variant_tables.cpp
                      LINKS tumble_exposure tumble_grid tumble_indices tumble_log tumble_maps tumble_selection
                            tumble_profiles tumble_table tumble_common tumble_version)
tumble_folder_library(tumble_info info SOURCES info/log_info.cpp LINKS tumble_log)
tumble_folder_library(tumble_penetration penetration SOURCES penetration/penetration_model.cpp
                      LINKS tumble_pipeline tumble_selection tumble_log tumble_physics tumble_common tumble_version)
# Figures and the report draw with the graphics library (render/graphics).
tumble_folder_library(tumble_plots plot SOURCES plot/paper_figures.cpp plot/bead_figures.cpp plot/penetration_figure.cpp
                      LINKS tumble_pipeline tumble_penetration tumble_graphics tumble_common)
tumble_folder_library(tumble_report report SOURCES report/run_report.cpp
                      LINKS tumble_plots tumble_pipeline tumble_log tumble_selection tumble_common tumble_version)

# The analysis layer as a whole, for the tests.
add_library(tumble_analysis INTERFACE)
target_link_libraries(tumble_analysis INTERFACE tumble_pipeline tumble_info tumble_penetration)

add_executable(tumble-analyze main.cpp)
target_link_libraries(tumble-analyze PRIVATE tumble_report tumble_plots tumble_info tumble_penetration tumble_pipeline CLI11::CLI11
                      tumble_warnings)
vtk_module_autoinit(TARGETS tumble_plots tumble_report tumble-analyze MODULES ${VTK_LIBRARIES})

# The Python module `tumble` (analysis/python/, docs/python.md): built when Debian's pybind11-dev
# and Python's headers are there, into build/python/ (importable from there: PYTHONPATH), and
# installed by `cmake --install` into the site-packages of the Python it was built for
# (/usr/bin/python3 by default). Its libraries are compiled position-independent for it.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 2.6 CONFIG QUIET)
if(Python_FOUND AND pybind11_FOUND)
  set(TUMBLE_HAVE_PYTHON ON PARENT_SCOPE)
  set(TUMBLE_HAVE_PYTHON ON)
  foreach(lib tumble_pipeline tumble_table tumble_exposure tumble_grid tumble_indices tumble_maps tumble_selection
              tumble_profiles tumble_log tumble_common)
    set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endforeach()
  pybind11_add_module(tumble_python MODULE python/tumble_module.cpp)
  set_target_properties(tumble_python PROPERTIES OUTPUT_NAME tumble LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  target_include_directories(tumble_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(tumble_python PRIVATE tumble_pipeline tumble_version tumble_warnings)
  install(TARGETS tumble_python LIBRARY DESTINATION ${Python_SITEARCH})
  message(STATUS "tumble: the Python module for ${Python_EXECUTABLE} (build/python/, installed to ${Python_SITEARCH})")
else()
  message(STATUS "tumble: no Python module (needs pybind11-dev and python3-dev: scripts/setup.sh installs them)")
endif()
