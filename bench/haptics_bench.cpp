// The force loop's step (contact query, proxy, friction, shading) on the
// 69k bunny and on the 1.1M-triangle subdivided bunny, with the device point
// sliding over the surface just below it as a stylus pressing on it does.
// Each benchmark iteration times 20,000 steps one by one and reports their
// percentiles as counters (the target is p99.9 <= 100 us, and the 1.1M case
// at most 1.5 times the 69k one). See docs/haptics.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "bench_meshes.h"
#include "shotpaint/haptics/loop_timing.h"
#include "shotpaint/haptics/proxy_renderer.h"

namespace shotpaint::bench {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kSteps = 20000;

// Device points coming down onto the surface and then a little under it
// along a smooth walk, and the velocities between them, at 1 kHz.
struct Path {
  std::vector<Vec3> points, velocities;
};

Path pressing_walk(const TriangleMesh& mesh, const TriangleBvh& bvh, double diagonal) {
  SurfaceWalk walk(mesh, bvh, 7);
  walk.restart();
  Path p;
  const double depth = 0.002 * diagonal, step = 0.0002 * diagonal;  // 0.2 diagonals a second
  Vec3 last = walk.position();
  for (int k = 0; k < kSteps; ++k) {
    const Vec3 on = walk.step(step);
    const SurfaceHit hit = bvh.closest_point(on);
    const Tri& t = mesh.triangles[hit.triangle];
    const Vec3 n = (mesh.positions[t[1]] - mesh.positions[t[0]])
                       .cross(mesh.positions[t[2]] - mesh.positions[t[0]])
                       .normalized();
    // Down from above onto the surface over the first 100 ticks, then pressing.
    const double offset = k < 100 ? depth * (1.0 - 2.0 * k / 100.0) : -depth;
    p.points.push_back(on + offset * n);
    p.velocities.push_back((on - last) * 1000.0);
    last = on;
  }
  return p;
}

void bm_step(benchmark::State& state, const TriangleMesh& (*mesh_of)(), bool shading,
             double radius_fraction, bool oriented = true) {
  const TriangleMesh& mesh = mesh_of();
  const TriangleBvh bvh(mesh, BvhOptions{oriented});
  const double diagonal = bounding_box(mesh).diagonal();
  const Path path = pressing_walk(mesh, bvh, diagonal);
  haptics::ProxyOptions o;
  o.stiffness = 1.0 / (0.001 * diagonal);  // 1 N at a thousandth of the size
  o.shading = shading;
  o.tool_radius = radius_fraction * diagonal;
  haptics::ProxyRenderer renderer(mesh, bvh, o);
  std::vector<double> us(kSteps);
  std::size_t contacts = 0;
  for (auto _ : state) {
    renderer.reset();
    contacts = 0;
    for (int k = 0; k < kSteps; ++k) {
      const Clock::time_point t0 = Clock::now();
      const haptics::ProxyResult r = renderer.step(path.points[k], path.velocities[k], 1e-3);
      us[std::size_t(k)] = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
      contacts += r.contact;
      benchmark::DoNotOptimize(r.force);
    }
  }
  const haptics::Percentiles p = haptics::percentiles_of(us);
  state.counters["p50_us"] = p.p50;
  state.counters["p99_us"] = p.p99;
  state.counters["p999_us"] = p.p999;
  state.counters["max_us"] = p.max;
  state.counters["contact_fraction"] = double(contacts) / kSteps;
  state.counters["triangles"] = double(mesh.triangles.size());
}

BENCHMARK_CAPTURE(bm_step, bunny_69k_point, &bunny, true, 0.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_step, bunny_1m_point, &subdivided_bunny, true, 0.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_step, bunny_69k_sphere, &bunny, true, 0.01)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_step, bunny_1m_sphere, &subdivided_bunny, true, 0.01)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_step, bunny_69k_unshaded, &bunny, false, 0.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_step, bunny_69k_sphere_unshaded, &bunny, false, 0.01)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_step, bunny_1m_sphere_unshaded, &subdivided_bunny, false, 0.01)
    ->Unit(benchmark::kMillisecond);
// The same steps with axis-aligned boxes alone, for comparison.
BENCHMARK_CAPTURE(bm_step, bunny_69k_sphere_aligned, &bunny, true, 0.01, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_step, bunny_1m_sphere_aligned, &subdivided_bunny, true, 0.01, false)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace shotpaint::bench
