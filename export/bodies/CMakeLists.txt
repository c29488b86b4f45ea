# Bodies of a split as plain files (3MF, STL): no OCCT, no CGAL.
add_library(shotpaint_bodies bodies_3mf.cpp bodies_stl.cpp)
target_include_directories(shotpaint_bodies PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shotpaint_bodies
  PUBLIC shotpaint_geometry
  PRIVATE PkgConfig::LIBZIP pugixml::pugixml)
