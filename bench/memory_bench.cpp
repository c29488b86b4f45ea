// Memory per leaf triangle after painting the bunny with a few hundred small
// strokes: the forest alone (nodes of every level, vertices, free lists) and
// the whole PaintedMesh (plus base mesh, BVH, vertex normals, undo history).
// One iteration: this is a size measurement, not a timing.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>

#include "bench_meshes.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint::bench {
namespace {

constexpr int kStrokes = 400;
constexpr int kSamplesPerStroke = 25;
constexpr double kRadiusOverDiagonal = 0.005;

double peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) * 1024.0;  // Linux reports kilobytes
}

double current_rss_bytes() {
  long pages_total = 0;
  long pages_resident = 0;
  std::FILE* statm = std::fopen("/proc/self/statm", "r");
  if (!statm) return 0.0;
  if (std::fscanf(statm, "%ld %ld", &pages_total, &pages_resident) != 2) pages_resident = 0;
  std::fclose(statm);
  return double(pages_resident) * double(sysconf(_SC_PAGESIZE));
}

void BM_MemoryPerLeaf(benchmark::State& state) {
  const TriangleMesh& mesh = bunny();
  const TriangleBvh walk_bvh(mesh);
  for (auto _ : state) {
    const double peak_before = peak_rss_bytes();
    const double rss_before = current_rss_bytes();
    PaintedMesh painted(mesh);
    const double radius = kRadiusOverDiagonal * painted.diagonal();
    SurfaceWalk walk(mesh, walk_bvh, 7u);
    for (int stroke = 0; stroke < kStrokes; ++stroke) {
      painted.begin_stroke();
      StrokeSample sample;
      sample.radius = radius;
      sample.material = Material(1 + stroke % 3);
      sample.position = walk.restart();
      for (int i = 0; i < kSamplesPerStroke; ++i) {
        sample.t = i;
        painted.add_sample(sample);
        sample.position = walk.step(0.5 * radius);
      }
      painted.end_stroke();
      painted.settle();
    }
    const double leaves = double(painted.forest().leaf_count());
    const double forest_bytes = double(painted.forest().memory_bytes());
    const double history_bytes = double(painted.history().memory_bytes());
    const double total_bytes = double(painted.memory_bytes());
    state.counters["leaves"] = leaves;
    state.counters["bytes_per_leaf_forest"] = forest_bytes / leaves;
    state.counters["bytes_per_leaf_history"] = history_bytes / leaves;
    state.counters["bytes_per_leaf_total"] = total_bytes / leaves;
    state.counters["total_MB"] = total_bytes / 1e6;
    // Peak RSS is per process: its delta means something only when this
    // benchmark runs first (or alone, with --benchmark_filter).
    state.counters["peak_rss_delta_MB"] = (peak_rss_bytes() - peak_before) / 1e6;
    state.counters["rss_delta_MB"] = (current_rss_bytes() - rss_before) / 1e6;
  }
}

BENCHMARK(BM_MemoryPerLeaf)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace shotpaint::bench
