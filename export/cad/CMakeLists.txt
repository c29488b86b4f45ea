# CAD parts through OpenCASCADE: reading STEP/IGES/BRep with names and
# colours, BRep text, lofts, tessellating with a face map, the B-rep split
# (skin and cut-through) and the route from a painting to it, checks of the
# bodies, STEP/IGES of bodies and of boundary curves. Only these translation
# units see OCCT (and never CGAL); its users see plain headers.
#
# Debian's OCCT package config defines its toolkits as imported targets without
# include directories, hence the explicit (SYSTEM: OCCT's headers are not
# warning-clean) include path. Its version file accepts only an exact version,
# so none is asked for (we build against Debian 12's 7.6.3); nor components: the
# DataExchange targets refer to the Visualization and ApplicationFramework ones.
find_package(OpenCASCADE REQUIRED)
add_library(shotpaint_cad
  src/bodies_step.cpp
  src/body_checks.cpp
  src/body_meshes.cpp
  src/brep_part.cpp
  src/brep_split.cpp
  src/brep_tessellation.cpp
  src/brep_text.cpp
  src/cut_split.cpp
  src/edge_curve_segments.cpp
  src/curve_edges.cpp
  src/curve_step.cpp
  src/measurable_faces.cpp
  src/section_loft.cpp
  src/skin_tool.cpp
  src/span_surface.cpp
  src/split_pieces.cpp
  src/split_painted_part.cpp
)
target_include_directories(shotpaint_cad PUBLIC include)
target_include_directories(shotpaint_cad SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(shotpaint_cad
  PUBLIC shotpaint_geometry shotpaint_split shotpaint_formats
  PRIVATE shotpaint_io TKernel TKMath TKG2d TKG3d TKGeomBase TKGeomAlgo TKBRep TKTopAlgo TKPrim TKMesh
          TKShHealing TKOffset TKBO TKBool TKXSBase TKSTEPBase TKSTEP TKIGES TKXDESTEP TKXDEIGES
          TKXCAF TKLCAF TKCAF)
# The OCCT side of BrepPart (occt_part.h), for OCCT translation units
# elsewhere: the tests that build shapes of their own.
set(SHOTPAINT_CAD_PRIVATE_INCLUDE "${CMAKE_CURRENT_SOURCE_DIR}/src" CACHE INTERNAL "")
