# Kernel tests: one GoogleTest executable, one source per kernel source.
set(SHOTPAINT_MESH_DIR "${CMAKE_SOURCE_DIR}/../shared/data/meshes")

add_executable(geometry_tests
  geometry/materials_test.cpp
  geometry/mesh_report_test.cpp
  geometry/preprocess_test.cpp
  geometry/primitive_distance_test.cpp
  geometry/paint/leaf_mesh_test.cpp
  geometry/paint/merge_back_test.cpp
  geometry/paint/paint_history_test.cpp
  geometry/paint/painted_mesh_test.cpp
  geometry/paint/sphere_paint_test.cpp
  geometry/paint/subdivision_forest_test.cpp
  geometry/paint/subdivision_test.cpp
  geometry/paint/triangle_bvh_test.cpp
  geometry/boundary/boundary_curves_test.cpp
  geometry/boundary/boundary_trace_test.cpp
  geometry/boundary/boundary_trim_test.cpp
  geometry/boundary/catmull_rom_test.cpp
  geometry/boundary/corner_filter_test.cpp
  geometry/boundary/curve_repaint_test.cpp
  geometry/boundary/painting_boundaries_test.cpp
  geometry/boundary/surface_projection_test.cpp
  geometry/boundary/trim_resolution_test.cpp
)
target_include_directories(geometry_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Some algorithm tests read the shared meshes, through the io library.
target_link_libraries(geometry_tests PRIVATE shotpaint_geometry shotpaint_io GTest::gtest_main)
target_compile_definitions(geometry_tests PRIVATE
  SHOTPAINT_MESH_DIR="${SHOTPAINT_MESH_DIR}"
  SHOTPAINT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/tmp")

# The kernel's files, each format with broken files of its own.
add_executable(io_tests
  geometry/io/colored_obj_test.cpp
  geometry/io/materials_file_test.cpp
  geometry/io/mesh_io_test.cpp
  geometry/io/mmu_segmentation_test.cpp
  geometry/io/painted_3mf_test.cpp
  geometry/io/stroke_file_test.cpp
  geometry/io/zip_package_test.cpp
)
target_include_directories(io_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(io_tests PRIVATE shotpaint_io GTest::gtest_main)
target_compile_definitions(io_tests PRIVATE
  SHOTPAINT_MESH_DIR="${SHOTPAINT_MESH_DIR}"
  SHOTPAINT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")

include(GoogleTest)
gtest_discover_tests(geometry_tests DISCOVERY_TIMEOUT 60)
gtest_discover_tests(io_tests DISCOVERY_TIMEOUT 60)

add_executable(haptics_tests
  haptics/falcon_device_test.cpp
  haptics/falcon_protocol_test.cpp
  haptics/force_shading_test.cpp
  haptics/haptic_loop_test.cpp
  haptics/loop_timing_test.cpp
  haptics/openhaptics_device_test.cpp
  haptics/paint_loop_test.cpp
  haptics/proxy_renderer_contact_test.cpp
  haptics/proxy_renderer_test.cpp
  haptics/simulated_device_test.cpp
  haptics/spacemouse_test.cpp
  haptics/spsc_ring_test.cpp
  haptics/stylus_paths_test.cpp
  haptics/triple_buffer_test.cpp
  haptics/workspace_mapping_test.cpp
)
target_include_directories(haptics_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(haptics_tests PRIVATE shotpaint_haptics shotpaint_io GTest::gtest_main)
# A stand-in for the vendor's OpenHaptics runtime (no Touch here): the same C
# entry points, loaded with dlopen by the tests as libHD.so would be.
add_library(fake_hd_runtime MODULE haptics/fake_hd_runtime.cpp)
set_target_properties(fake_hd_runtime PROPERTIES PREFIX "" OUTPUT_NAME "fake_libHD")
target_include_directories(fake_hd_runtime PRIVATE ${CMAKE_SOURCE_DIR}/haptics/src)  # hd_abi.h
add_dependencies(haptics_tests fake_hd_runtime)
target_compile_definitions(haptics_tests PRIVATE
  SHOTPAINT_FAKE_HD="$<TARGET_FILE:fake_hd_runtime>"
  SHOTPAINT_MESH_DIR="${SHOTPAINT_MESH_DIR}"
  SHOTPAINT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
gtest_discover_tests(haptics_tests DISCOVERY_TIMEOUT 60)

# Command-line tests drive the real `shotpaint` binary (and PrusaSlicer where
# installed) with Debian's Python.
if(TARGET shotpaint AND NOT SHOTPAINT_SANITIZE)
  add_test(NAME cli_tests
    COMMAND /usr/bin/python3 -m unittest -v test_cli test_prusaslicer test_boundary_cli test_trim_cli test_split_cli test_demo_cli test_haptics_cli
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
  set_tests_properties(cli_tests PROPERTIES
    ENVIRONMENT "SHOTPAINT_BIN=$<TARGET_FILE:shotpaint>;SHOTPAINT_MESH_DIR=${SHOTPAINT_MESH_DIR};SHOTPAINT_FAKE_HD=$<TARGET_FILE:fake_hd_runtime>"
    TIMEOUT 900)
endif()

# The export libraries' tests, and the sample parts'.
if(SHOTPAINT_BUILD_EXPORT)
  add_subdirectory(export)
  add_subdirectory(cli/samples)
endif()

# The command line and the Python module split a part alike.
if(TARGET shotpaint AND TARGET _shotpaint)
  add_test(NAME split_parity_tests
    COMMAND /usr/bin/python3 -m unittest -v test_split_parity
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
  set_tests_properties(split_parity_tests PROPERTIES
    ENVIRONMENT "SHOTPAINT_BIN=$<TARGET_FILE:shotpaint>;PYTHONPATH=${SHOTPAINT_PYTHON_DIR}"
    TIMEOUT 600)
endif()

# The workbench's import layers, read from its sources (no FreeCAD needed).
add_test(NAME workbench_layer_tests
  COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
          ${CMAKE_CURRENT_SOURCE_DIR}/freecad_workbench/test_import_layers.py)

# The Python module's tests, with the Python FreeCAD uses.
if(TARGET _shotpaint)
  add_test(NAME plugin_tests
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/plugin)
  set_tests_properties(plugin_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${SHOTPAINT_PYTHON_DIR};SHOTPAINT_MESH_DIR=${SHOTPAINT_MESH_DIR}"
    TIMEOUT 600)
  # The workbench in the real FreeCAD 0.20.2: headless, and its GUI under Xvfb.
  find_program(FREECADCMD freecadcmd)
  if(FREECADCMD)
    add_test(NAME freecad_tests
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/freecad_workbench/run_tests.sh --build ${CMAKE_BINARY_DIR})
    set_tests_properties(freecad_tests PROPERTIES
      ENVIRONMENT "SHOTPAINT_MESH_DIR=${SHOTPAINT_MESH_DIR}"
      TIMEOUT 900)
    find_program(XVFB_RUN xvfb-run)
    if(XVFB_RUN)
      add_test(NAME freecad_gui_tests
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/freecad_workbench/run_gui_tests.sh --build ${CMAKE_BINARY_DIR})
      set_tests_properties(freecad_gui_tests PROPERTIES
        ENVIRONMENT "SHOTPAINT_MESH_DIR=${SHOTPAINT_MESH_DIR}"
        TIMEOUT 900)
    endif()
  endif()
endif()
