# The painting kernel: mesh hierarchy, painting, merge-back, undo, and mesh
# file formats. No FreeCAD, OCCT or haptics here.
add_library(shotpaint_geometry
  src/atomic_file.cpp
  src/boundary_curves.cpp
  src/boundary_trace.cpp
  src/boundary_trim.cpp
  src/trim_resolution.cpp
  src/catmull_rom.cpp
  src/corner_filter.cpp
  src/curve_repaint.cpp
  src/curve_repaint_split.cpp
  src/default_part.cpp
  src/leaf_mesh.cpp
  src/materials.cpp
  src/merge_back.cpp
  src/mesh_io.cpp
  src/mesh_report.cpp
  src/mmu_segmentation.cpp
  src/obj_io.cpp
  src/off_io.cpp
  src/paint_history.cpp
  src/painted_3mf.cpp
  src/painted_mesh.cpp
  src/ply_io.cpp
  src/colored_obj.cpp
  src/colored_ply.cpp
  src/preprocess.cpp
  src/primitive_distance.cpp
  src/sphere_paint.cpp
  src/stl_io.cpp
  src/stroke_file.cpp
  src/subdivision.cpp
  src/subdivision_forest.cpp
  src/surface_projection.cpp
  src/triangle_bvh.cpp
  src/zip_package.cpp
)
target_include_directories(shotpaint_geometry PUBLIC include)
target_link_libraries(shotpaint_geometry
  PUBLIC Eigen3::Eigen
  PRIVATE OpenMeshCore nlohmann_json::nlohmann_json PkgConfig::LIBZIP pugixml::pugixml)
target_compile_definitions(shotpaint_geometry PRIVATE _USE_MATH_DEFINES)
