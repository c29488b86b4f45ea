# Pictures of parts and bodies (PNG) rendered by POV-Ray, a real ray tracer
# run as a separate program. Plain C++: no OCCT, no CGAL.
add_library(shotpaint_render
  pov_scene.cpp
  render_png.cpp
)
target_include_directories(shotpaint_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shotpaint_render PUBLIC shotpaint_geometry)
