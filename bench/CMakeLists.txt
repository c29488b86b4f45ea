# Speed and memory benchmarks of the painting kernel (Google Benchmark).
# Never run as tests; see docs/benchmarks.md for what each one measures.
# The benchmarks read the shared test meshes; the product never does.
set(SHOTPAINT_MESH_DIR "${CMAKE_SOURCE_DIR}/../shared/data/meshes")

add_executable(paint_bench
  bench_meshes.cpp
  huge_triangle_bench.cpp
  load_bench.cpp
  memory_bench.cpp
  stroke_sample_bench.cpp
)
target_link_libraries(paint_bench PRIVATE shotpaint_geometry shotpaint_io benchmark::benchmark_main)
target_compile_definitions(paint_bench PRIVATE
  SHOTPAINT_MESH_DIR="${SHOTPAINT_MESH_DIR}"
  SHOTPAINT_BENCH_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/tmp")

# Region boundaries (trace, corner filter, smoothing and projection) on the
# painted 1.1M-triangle bunny; see docs/boundaries.md.
add_executable(boundary_bench
  bench_meshes.cpp
  boundary_bench.cpp
)
target_link_libraries(boundary_bench PRIVATE shotpaint_geometry shotpaint_io benchmark::benchmark_main)
target_compile_definitions(boundary_bench PRIVATE SHOTPAINT_MESH_DIR="${SHOTPAINT_MESH_DIR}")

# The CAD split (export/cad) step by step on three parts: the generated
# toothbrush and two of occt-misc's STEP files (see split_cases.cpp and
# docs/split_benchmarks.md). split_case writes what bench/split_vs_freecad.py
# needs to run the same split with `shotpaint split` and with FreeCAD.
if(TARGET shotpaint_cad)
  set(SHOTPAINT_OCCT_DATA "/usr/share/opencascade/data" CACHE PATH "occt-misc's sample CAD files")
  add_library(shotpaint_split_cases STATIC split_cases.cpp)
  target_link_libraries(shotpaint_split_cases PUBLIC shotpaint_cad shotpaint_samples)
  target_compile_definitions(shotpaint_split_cases PRIVATE SHOTPAINT_OCCT_DATA="${SHOTPAINT_OCCT_DATA}")

  add_executable(split_bench split_bench.cpp)
  target_link_libraries(split_bench PRIVATE shotpaint_split_cases benchmark::benchmark_main)
  target_compile_definitions(split_bench PRIVATE SHOTPAINT_BENCH_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")

  add_executable(split_case split_case.cpp)
  target_link_libraries(split_case PRIVATE shotpaint_split_cases shotpaint_formats shotpaint_io
    nlohmann_json::nlohmann_json)
endif()

# The haptic force loop's step on the 69k and 1.1M-triangle bunnies; see
# docs/haptics.md.
add_executable(haptics_bench
  bench_meshes.cpp
  haptics_bench.cpp
)
target_link_libraries(haptics_bench PRIVATE shotpaint_haptics shotpaint_io benchmark::benchmark_main)
target_compile_definitions(haptics_bench PRIVATE SHOTPAINT_MESH_DIR="${SHOTPAINT_MESH_DIR}")
