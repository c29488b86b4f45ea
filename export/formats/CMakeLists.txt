# Plain file formats beyond the kernel's: the bodies of a split as 3MF and
# STL, boundary curves as JSON and OBJ polylines. No OCCT, no CGAL.
add_library(shotpaint_formats
  src/bodies_3mf.cpp
  src/bodies_stl.cpp
  src/curve_files.cpp
)
target_include_directories(shotpaint_formats PUBLIC include)
target_link_libraries(shotpaint_formats
  PUBLIC shotpaint_geometry shotpaint_io
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::LIBZIP pugixml::pugixml)
