# Mesh split with CGAL's corefinement: the only translation unit that sees
# CGAL (exact kernel, GMP), never next to OCCT.
find_package(CGAL REQUIRED)
add_library(shotpaint_mesh_split mesh_split_cgal.cpp)
target_include_directories(shotpaint_mesh_split PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shotpaint_mesh_split
  PUBLIC shotpaint_geometry shotpaint_bodies
  PRIVATE CGAL::CGAL)
