// Loading a 1.1M-triangle part: read_stl on a binary STL of the subdivided
// bunny (written once per process), and building a PaintedMesh (BVH, forest,
// vertex normals) from the mesh read, timed separately.
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <memory>

#include "bench_meshes.h"
#include "shotpaint/geometry/io/mesh_io.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint::bench {
namespace {

// The STL lives as long as the process and is removed at exit.
class TemporaryStl {
 public:
  TemporaryStl() : path_(std::filesystem::path(SHOTPAINT_BENCH_TMP) / "subdivided-bunny.stl") {
    write_stl(path_, subdivided_bunny());
  }
  ~TemporaryStl() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

const std::filesystem::path& subdivided_bunny_stl() {
  static const TemporaryStl file;
  return file.path();
}

void BM_ReadStl(benchmark::State& state) {
  const std::filesystem::path& path = subdivided_bunny_stl();
  std::size_t triangles = 0;
  std::size_t vertices = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    TriangleMesh mesh = read_stl(path);
    const auto end = std::chrono::steady_clock::now();
    state.SetIterationTime(elapsed_us(start, end) * 1e-6);
    triangles = mesh.triangles.size();
    vertices = mesh.positions.size();
    benchmark::DoNotOptimize(mesh);
  }
  state.counters["triangles"] = double(triangles);
  state.counters["vertices"] = double(vertices);
  state.counters["file_MB"] = double(std::filesystem::file_size(path)) / 1e6;
}

void BM_ConstructPaintedMesh(benchmark::State& state) {
  static const TriangleMesh loaded = read_stl(subdivided_bunny_stl());
  double memory_bytes = 0.0;
  for (auto _ : state) {
    TriangleMesh copy = loaded;  // the copy is not part of the construction
    const auto start = std::chrono::steady_clock::now();
    auto painted = std::make_unique<PaintedMesh>(std::move(copy));
    const auto end = std::chrono::steady_clock::now();
    state.SetIterationTime(elapsed_us(start, end) * 1e-6);
    memory_bytes = double(painted->memory_bytes());
    painted.reset();  // destruction is not timed either
  }
  state.counters["triangles"] = double(loaded.triangles.size());
  state.counters["memory_MB"] = memory_bytes / 1e6;
}

BENCHMARK(BM_ReadStl)->Iterations(5)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ConstructPaintedMesh)->Iterations(5)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace shotpaint::bench
