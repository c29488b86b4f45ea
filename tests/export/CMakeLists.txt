# Export tests: one GoogleTest executable, one source per export source. The
# STEP/IGES tests read the files back with OpenCASCADE's own readers.
find_package(OpenCASCADE REQUIRED)
add_executable(export_tests
  curve_files_test.cpp
  curve_step_test.cpp
  brep_part_test.cpp
  brep_tessellation_test.cpp
)
target_include_directories(export_tests SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(export_tests PRIVATE
  shotpaint_curve_files shotpaint_occt_curves shotpaint_brep nlohmann_json::nlohmann_json GTest::gtest_main
  TKernel TKMath TKG3d TKGeomBase TKGeomAlgo TKBRep TKTopAlgo TKPrim TKXSBase TKSTEP TKIGES)
target_compile_definitions(export_tests PRIVATE
  SHOTPAINT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/tmp")
include(GoogleTest)
gtest_discover_tests(export_tests DISCOVERY_TIMEOUT 60)
