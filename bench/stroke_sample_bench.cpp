// Latency of one stroke sample (subdivide, paint, merge) on the bunny and on
// the bunny subdivided to 1.1M triangles, for three brush radii. Every sample
// is timed on its own so the counters can report the tail, which is what a
// haptic loop feels; the walk that produces the path is left out of the time.
// Wall-clock percentiles (p50_us...) are what the targets name; thread CPU time
// percentiles (cpu_p50_us...) are reported too because the benchmark machine is
// shared and wall time includes time spent waiting for a core.
#include <benchmark/benchmark.h>

#include <chrono>
#include <vector>

#include "bench_meshes.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint::bench {
namespace {

constexpr int kSamplesPerStroke = 50;
constexpr int kMaterialCycle = 3;  // materials 1, 2, 3, 1, ...

// state.range(0): 0 = bunny (69k), 1 = subdivided bunny (1.1M).
// state.range(1): R_tool in tenths of a percent of the bounding-box diagonal.
void BM_StrokeSample(benchmark::State& state) {
  const TriangleMesh& mesh = state.range(0) == 0 ? bunny() : subdivided_bunny();
  PaintedMesh painted(mesh);
  const double radius = painted.diagonal() * double(state.range(1)) / 1000.0;
  const TriangleBvh walk_bvh(mesh);
  SurfaceWalk walk(mesh, walk_bvh, 20240611u);

  std::vector<double> durations_us;
  std::vector<double> cpu_us;
  // CPU time by place in the stroke, to see where the tail comes from.
  std::vector<double> first_cpu_us, middle_cpu_us, last_cpu_us;
  durations_us.reserve(std::size_t(state.max_iterations));
  cpu_us.reserve(std::size_t(state.max_iterations));
  long sample_index = 0;
  long contacts = 0;
  for (auto _ : state) {
    const int in_stroke = int(sample_index % kSamplesPerStroke);
    const long stroke = sample_index / kSamplesPerStroke;
    StrokeSample sample;
    sample.t = in_stroke;
    sample.position = walk.step(0.5 * radius);
    sample.radius = radius;
    sample.material = Material(1 + stroke % kMaterialCycle);

    const double cpu_start = thread_cpu_us();
    const auto start = std::chrono::steady_clock::now();
    if (in_stroke == 0) painted.begin_stroke();
    const SampleResult result = painted.add_sample(sample);
    if (in_stroke == kSamplesPerStroke - 1) painted.end_stroke();
    const auto end = std::chrono::steady_clock::now();
    const double cpu = thread_cpu_us() - cpu_start;
    cpu_us.push_back(cpu);
    (in_stroke == 0                       ? first_cpu_us
     : in_stroke == kSamplesPerStroke - 1 ? last_cpu_us
                                          : middle_cpu_us)
        .push_back(cpu);

    benchmark::DoNotOptimize(result);
    contacts += result.contact ? 1 : 0;
    const double us = elapsed_us(start, end);
    durations_us.push_back(us);
    state.SetIterationTime(us * 1e-6);
    ++sample_index;
  }
  painted.end_stroke();  // a last, unfinished stroke (not timed)

  const LatencySummary summary = summarize_us(durations_us);
  state.counters["p50_us"] = summary.p50_us;
  state.counters["p90_us"] = summary.p90_us;
  state.counters["p99_us"] = summary.p99_us;
  state.counters["max_us"] = summary.max_us;
  const LatencySummary cpu = summarize_us(cpu_us);
  state.counters["cpu_p50_us"] = cpu.p50_us;
  state.counters["cpu_p99_us"] = cpu.p99_us;
  state.counters["cpu_first_p50_us"] = summarize_us(first_cpu_us).p50_us;
  state.counters["cpu_middle_p50_us"] = summarize_us(middle_cpu_us).p50_us;
  state.counters["cpu_middle_p99_us"] = summarize_us(middle_cpu_us).p99_us;
  state.counters["cpu_last_p50_us"] = summarize_us(last_cpu_us).p50_us;
  state.counters["leaves"] = double(painted.forest().leaf_count());
  state.counters["base_tris"] = double(mesh.triangles.size());
  state.counters["contact_pct"] = 100.0 * double(contacts) / double(sample_index);
}

BENCHMARK(BM_StrokeSample)
    ->ArgNames({"mesh", "r_permille"})
    ->ArgsProduct({{0, 1}, {5, 10, 30}})
    ->Iterations(3000)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace shotpaint::bench
