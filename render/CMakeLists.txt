# The graphics library: headless OpenGL (OSMesa under VTK), line charts and the drum's outline,
# shared by the drum picture (render/scene) and tumble-analyze's figures (analysis/plot).
add_library(tumble_graphics STATIC graphics/offscreen_context.cpp graphics/figure.cpp graphics/drum_outline.cpp)
target_include_directories(tumble_graphics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tumble_graphics PUBLIC ${VTK_LIBRARIES} ${OSMESA_LIBRARY} tumble_common PRIVATE tumble_warnings)

add_library(tumble_scene STATIC scene/drum_scene.cpp)
target_link_libraries(tumble_scene PUBLIC tumble_graphics tumble_log PRIVATE tumble_warnings)
vtk_module_autoinit(TARGETS tumble_graphics tumble_scene MODULES ${VTK_LIBRARIES})

add_executable(tumble-render main.cpp)
target_link_libraries(tumble-render PRIVATE tumble_scene tumble_analysis CLI11::CLI11 tumble_warnings)
vtk_module_autoinit(TARGETS tumble-render MODULES ${VTK_LIBRARIES})
