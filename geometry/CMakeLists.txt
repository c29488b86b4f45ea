# The painting kernel, in two libraries. No FreeCAD, OCCT or haptics here.
#
# shotpaint_geometry: the algorithms, by stage. The mesh basics (types,
# errors, distances, materials, mesh checks and repair) at the top; paint/:
# the bisection forest, subdivision, the sphere brush, merge-back, undo, the
# BVH; boundary/: tracing, the corner filter, trimming, Catmull-Rom,
# projection onto the surface, smooth curves, repainting to them, and the
# pipeline from a painting to its smooth boundaries.
add_library(shotpaint_geometry
  src/materials.cpp
  src/mesh_report.cpp
  src/preprocess.cpp
  src/primitive_distance.cpp
  src/paint/leaf_mesh.cpp
  src/paint/merge_back.cpp
  src/paint/paint_history.cpp
  src/paint/painted_mesh.cpp
  src/paint/sphere_paint.cpp
  src/paint/subdivision.cpp
  src/paint/subdivision_forest.cpp
  src/paint/triangle_bvh.cpp
  src/boundary/boundary_curves.cpp
  src/boundary/boundary_trace.cpp
  src/boundary/boundary_trim.cpp
  src/boundary/catmull_rom.cpp
  src/boundary/corner_filter.cpp
  src/boundary/curve_repaint.cpp
  src/boundary/curve_repaint_split.cpp
  src/boundary/painting_boundaries.cpp
  src/boundary/surface_projection.cpp
  src/boundary/trim_resolution.cpp
)
target_include_directories(shotpaint_geometry PUBLIC include)
# OpenMesh's half-edge mesh does the edge flips and collapses of preprocess.cpp.
target_link_libraries(shotpaint_geometry
  PUBLIC Eigen3::Eigen
  PRIVATE OpenMeshCore)
target_compile_definitions(shotpaint_geometry PRIVATE _USE_MATH_DEFINES)

# shotpaint_io: the kernel's files. Meshes (STL, OBJ, OFF, PLY, 3MF), the
# painted 3MF and PrusaSlicer's painting encoding, stroke sessions and
# materials (JSON), coloured OBJ and PLY, zip packages, atomic writes.
add_library(shotpaint_io
  src/io/atomic_file.cpp
  src/io/colored_obj.cpp
  src/io/colored_ply.cpp
  src/io/materials_file.cpp
  src/io/mesh_io.cpp
  src/io/mmu_segmentation.cpp
  src/io/obj_io.cpp
  src/io/off_io.cpp
  src/io/painted_3mf.cpp
  src/io/ply_io.cpp
  src/io/stl_io.cpp
  src/io/stroke_file.cpp
  src/io/zip_package.cpp
)
target_include_directories(shotpaint_io PUBLIC include)
target_link_libraries(shotpaint_io
  PUBLIC shotpaint_geometry
  PRIVATE OpenMeshCore nlohmann_json::nlohmann_json PkgConfig::LIBZIP pugixml::pugixml)
