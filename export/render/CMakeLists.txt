# Pictures of parts and bodies (PNG) rendered by POV-Ray, a real ray tracer
# run as a separate program. Plain C++: no OCCT, no CGAL.
add_library(shotpaint_render
  src/pov_scene.cpp
  src/render_png.cpp
)
target_include_directories(shotpaint_render PUBLIC include)
target_link_libraries(shotpaint_render PUBLIC shotpaint_geometry shotpaint_formats shotpaint_io)
