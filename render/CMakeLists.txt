# The graphics library: headless OpenGL (OSMesa under VTK), line charts and the drum's outline,
# shared by the drum picture (render/scene) and tumble-analyze's figures (analysis/plot).
tumble_folder_library(tumble_graphics graphics SOURCES graphics/offscreen_context.cpp graphics/figure.cpp graphics/drum_outline.cpp graphics/color_bar.cpp
                      LINKS ${VTK_LIBRARIES} ${OSMESA_LIBRARY} tumble_common)
tumble_folder_library(tumble_scene scene SOURCES scene/drum_scene.cpp LINKS tumble_graphics tumble_log tumble_common)
vtk_module_autoinit(TARGETS tumble_graphics tumble_scene MODULES ${VTK_LIBRARIES})

# tumble-render selects frames and populations as tumble-analyze does, through the library both
# stand on (sim/selection); it links nothing of analysis/.
add_executable(tumble-render main.cpp)
target_link_libraries(tumble-render PRIVATE tumble_scene tumble_selection CLI11::CLI11 tumble_warnings)
vtk_module_autoinit(TARGETS tumble-render MODULES ${VTK_LIBRARIES})
