# CAD parts through OpenCASCADE: reading STEP/IGES/BRep with names and colours,
# tessellating with a face map, the bundled toothbrush. Only these translation
# units see OCCT (and never CGAL).
find_package(OpenCASCADE REQUIRED)
add_library(shotpaint_brep
  brep_part.cpp
  brep_tessellation.cpp
  toothbrush.cpp
  bodies_step.cpp
  body_meshes.cpp
  body_checks.cpp
  curve_edges.cpp
  brep_split.cpp
  brep_text.cpp
)
target_include_directories(shotpaint_brep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(shotpaint_brep SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(shotpaint_brep
  PUBLIC shotpaint_geometry shotpaint_bodies
  PRIVATE shotpaint_occt_support TKernel TKMath TKG2d TKG3d TKGeomBase TKGeomAlgo TKBRep TKTopAlgo TKPrim TKMesh
          TKShHealing TKOffset TKBO TKBool TKXSBase TKSTEP TKIGES TKXDESTEP TKXDEIGES TKXCAF
          TKLCAF TKCAF)
