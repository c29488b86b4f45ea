# Export tests: one GoogleTest executable, one source per export source. The
# STEP/IGES tests read the files back with OpenCASCADE's own readers.
find_package(OpenCASCADE REQUIRED)
find_package(ZLIB REQUIRED)  # render_png_test reads the PNGs back itself
add_executable(export_tests
  curve_files_test.cpp
  curve_step_test.cpp
  brep_part_test.cpp
  brep_text_test.cpp
  brep_tessellation_test.cpp
  bodies_3mf_test.cpp
  bodies_stl_test.cpp
  bodies_step_test.cpp
  brep_split_test.cpp
  body_checks_test.cpp
  pov_scene_test.cpp
  render_png_test.cpp
)
target_include_directories(export_tests SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(export_tests PRIVATE
  shotpaint_curve_files shotpaint_occt_curves shotpaint_brep shotpaint_bodies shotpaint_render nlohmann_json::nlohmann_json GTest::gtest_main PkgConfig::LIBZIP ZLIB::ZLIB
  TKernel TKMath TKG3d TKGeomBase TKGeomAlgo TKBRep TKTopAlgo TKPrim TKXSBase TKSTEP TKIGES)
target_compile_definitions(export_tests PRIVATE
  SHOTPAINT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/tmp")
include(GoogleTest)
gtest_discover_tests(export_tests DISCOVERY_TIMEOUT 60)

# The mesh split has its own test program: CGAL's headers stay out of the
# OCCT tests' translation units.
add_executable(mesh_split_tests mesh_split_test.cpp)
target_link_libraries(mesh_split_tests PRIVATE shotpaint_mesh_split GTest::gtest_main)
target_compile_definitions(mesh_split_tests PRIVATE
  SHOTPAINT_MESH_DIR="${SHOTPAINT_MESH_DIR}" SHOTPAINT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
gtest_discover_tests(mesh_split_tests DISCOVERY_TIMEOUT 60)
