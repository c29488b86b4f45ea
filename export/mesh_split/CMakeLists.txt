# Mesh split with CGAL's corefinement: mesh_split_cgal.cpp is the only
# translation unit that sees CGAL (exact predicates, GMP), never next to OCCT;
# the tools it cuts with are built in plain code (skin_tool, sweep_tube).
find_package(CGAL REQUIRED)
add_library(shotpaint_mesh_split mesh_split_cgal.cpp skin_tool.cpp sweep_tube.cpp)
target_include_directories(shotpaint_mesh_split PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shotpaint_mesh_split
  PUBLIC shotpaint_geometry shotpaint_bodies
  PRIVATE CGAL::CGAL)
