# Mesh split with CGAL's corefinement: mesh_split_cgal.cpp sees CGAL's
# Booleans (exact predicates, GMP) and span_patch_cgal.cpp its hole filling,
# never next to OCCT; the tools it cuts with are built in plain code
# (skin_tool, sweep_tube, span_bodies), and split_painted_mesh.cpp is the
# route from a painting to it.
find_package(CGAL REQUIRED)
add_library(shotpaint_mesh_split
  src/mesh_split_cgal.cpp
  src/skin_tool.cpp
  src/span_bodies.cpp
  src/span_patch_cgal.cpp
  src/split_painted_mesh.cpp
  src/sweep_tube.cpp
)
target_include_directories(shotpaint_mesh_split PUBLIC include)
target_link_libraries(shotpaint_mesh_split
  PUBLIC shotpaint_geometry shotpaint_split shotpaint_formats
  PRIVATE CGAL::CGAL)
