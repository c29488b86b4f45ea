# The export libraries' tests: one GoogleTest program per library, one source
# per library source. The CAD tests read their files back with OpenCASCADE's
# own readers; the mesh split has a program of its own so CGAL never meets
# OCCT in a translation unit.
include(GoogleTest)
find_package(OpenCASCADE REQUIRED)
find_package(ZLIB REQUIRED)  # render_png_test reads the PNGs back itself
set(SHOTPAINT_EXPORT_TEST_TMP "${CMAKE_CURRENT_BINARY_DIR}/tmp")
file(MAKE_DIRECTORY "${SHOTPAINT_EXPORT_TEST_TMP}")

add_executable(split_tests split/split_options_test.cpp)
target_include_directories(split_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(split_tests PRIVATE shotpaint_split GTest::gtest_main)
gtest_discover_tests(split_tests DISCOVERY_TIMEOUT 60)

add_executable(formats_tests
  formats/bodies_3mf_test.cpp
  formats/bodies_stl_test.cpp
  formats/curve_files_test.cpp
)
target_include_directories(formats_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(formats_tests PRIVATE shotpaint_formats nlohmann_json::nlohmann_json
  PkgConfig::LIBZIP GTest::gtest_main)
target_compile_definitions(formats_tests PRIVATE SHOTPAINT_TEST_TMP="${SHOTPAINT_EXPORT_TEST_TMP}")
gtest_discover_tests(formats_tests DISCOVERY_TIMEOUT 60)

add_executable(cad_tests
  cad/bodies_step_test.cpp
  cad/body_checks_test.cpp
  cad/brep_part_test.cpp
  cad/brep_split_test.cpp
  cad/brep_tessellation_test.cpp
  cad/brep_text_test.cpp
  cad/curve_step_test.cpp
  cad/edge_curve_segments_test.cpp
  cad/measurable_faces_test.cpp
  cad/section_loft_test.cpp
  cad/skin_tool_test.cpp
  cad/split_painted_part_test.cpp
)
target_include_directories(cad_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests ${SHOTPAINT_CAD_PRIVATE_INCLUDE})
target_include_directories(cad_tests SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(cad_tests PRIVATE shotpaint_cad shotpaint_samples shotpaint_io
  nlohmann_json::nlohmann_json GTest::gtest_main
  TKernel TKMath TKG3d TKGeomBase TKGeomAlgo TKBRep TKTopAlgo TKPrim TKFillet TKXSBase TKSTEP TKIGES)
target_compile_definitions(cad_tests PRIVATE SHOTPAINT_TEST_TMP="${SHOTPAINT_EXPORT_TEST_TMP}"
  SHOTPAINT_FREECAD_CHECK="${CMAKE_SOURCE_DIR}/tests/freecad/check_step_bodies.py")
gtest_discover_tests(cad_tests DISCOVERY_TIMEOUT 60)

add_executable(mesh_split_tests
  mesh_split/mesh_split_test.cpp
  mesh_split/span_patch_test.cpp
  mesh_split/split_painted_mesh_test.cpp
)
target_include_directories(mesh_split_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests
  ${CMAKE_SOURCE_DIR}/export/mesh_split/src)
target_link_libraries(mesh_split_tests PRIVATE shotpaint_mesh_split shotpaint_io GTest::gtest_main)
target_compile_definitions(mesh_split_tests PRIVATE
  SHOTPAINT_MESH_DIR="${SHOTPAINT_MESH_DIR}" SHOTPAINT_TEST_TMP="${SHOTPAINT_EXPORT_TEST_TMP}")
gtest_discover_tests(mesh_split_tests DISCOVERY_TIMEOUT 60)

add_executable(render_tests
  render/pov_scene_test.cpp
  render/render_png_test.cpp
)
target_include_directories(render_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(render_tests PRIVATE shotpaint_render ZLIB::ZLIB GTest::gtest_main)
target_compile_definitions(render_tests PRIVATE SHOTPAINT_TEST_TMP="${SHOTPAINT_EXPORT_TEST_TMP}")
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60)
