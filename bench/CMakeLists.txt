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
target_link_libraries(paint_bench PRIVATE shotpaint_geometry benchmark::benchmark_main)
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
target_link_libraries(boundary_bench PRIVATE shotpaint_geometry benchmark::benchmark_main)
target_compile_definitions(boundary_bench PRIVATE SHOTPAINT_MESH_DIR="${SHOTPAINT_MESH_DIR}")
