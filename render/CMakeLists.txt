# The headless OpenGL module (OSMesa under VTK), shared by tumble-render and tumble-analyze's plots.
add_library(tumble_offscreen STATIC offscreen/offscreen_context.cpp)
target_include_directories(tumble_offscreen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tumble_offscreen PUBLIC ${VTK_LIBRARIES} ${OSMESA_LIBRARY} tumble_case PRIVATE tumble_warnings)

add_library(tumble_scene STATIC scene/drum_scene.cpp)
target_link_libraries(tumble_scene PUBLIC tumble_offscreen tumble_log PRIVATE tumble_warnings)
vtk_module_autoinit(TARGETS tumble_offscreen tumble_scene MODULES ${VTK_LIBRARIES})

add_executable(tumble-render main.cpp)
target_link_libraries(tumble-render PRIVATE tumble_scene tumble_analysis CLI11::CLI11 tumble_warnings)
vtk_module_autoinit(TARGETS tumble-render MODULES ${VTK_LIBRARIES})
