// One dab (R_tool = 1) at the centroid of a single equilateral triangle whose
// edges are 10, 100 or 1000 times R_tool. Local subdivision should only visit
// leaves meeting the influence region, so the cost and the leaves created must
// not grow with the triangle's size. The fresh one-triangle PaintedMesh each
// iteration needs is built outside the timed region and reported separately;
// its arrays start empty, so the dab also pays for growing them. The "warm"
// variant paints the same dab on one mesh and undoes it between iterations,
// so the arrays keep their capacity: the cost of the algorithm alone.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>

#include "bench_meshes.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint::bench {
namespace {

TriangleMesh equilateral_triangle(double edge) {
  TriangleMesh mesh;
  mesh.positions = {Vec3(0.0, 0.0, 0.0), Vec3(edge, 0.0, 0.0),
                    Vec3(0.5 * edge, 0.5 * std::sqrt(3.0) * edge, 0.0)};
  mesh.triangles = {{0, 1, 2}};
  return mesh;
}

// A material-1 dab of `radius` at the triangle's centroid.
StrokeSample dab_at_centroid(const TriangleMesh& triangle, double radius) {
  StrokeSample dab;
  dab.position = (triangle.positions[0] + triangle.positions[1] + triangle.positions[2]) / 3.0;
  dab.radius = radius;
  dab.material = 1;
  return dab;
}

// state.range(0): edge length in multiples of R_tool.
void BM_HugeTriangleDab(benchmark::State& state) {
  constexpr double kRadius = 1.0;
  const TriangleMesh triangle = equilateral_triangle(double(state.range(0)) * kRadius);
  const StrokeSample dab = dab_at_centroid(triangle, kRadius);

  double construct_us = 0.0;
  std::size_t leaves_created = 0;
  std::size_t leaves_after = 0;
  for (auto _ : state) {
    const auto built = std::chrono::steady_clock::now();
    PaintedMesh painted(triangle);
    const auto start = std::chrono::steady_clock::now();
    painted.begin_stroke();
    const SampleResult result = painted.add_sample(dab);
    painted.end_stroke();
    painted.settle();
    const auto end = std::chrono::steady_clock::now();
    construct_us += elapsed_us(built, start);
    state.SetIterationTime(elapsed_us(start, end) * 1e-6);
    leaves_created = result.leaves_added;
    leaves_after = painted.forest().leaf_count();
  }
  state.counters["leaves_created"] = double(leaves_created);
  state.counters["leaves_after_merge"] = double(leaves_after);
  state.counters["construct_us"] = construct_us / double(state.iterations());
}

void BM_HugeTriangleDabWarm(benchmark::State& state) {
  constexpr double kRadius = 1.0;
  const TriangleMesh triangle = equilateral_triangle(double(state.range(0)) * kRadius);
  const StrokeSample dab = dab_at_centroid(triangle, kRadius);
  PaintedMesh painted(triangle);
  const auto paint_dab = [&] {
    painted.begin_stroke();
    const SampleResult result = painted.add_sample(dab);
    painted.end_stroke();
    painted.settle();
    return result;
  };
  paint_dab();  // grows the arrays once, untimed
  if (!painted.undo()) state.SkipWithError("the dab left no undo step");

  std::size_t leaves_created = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const SampleResult result = paint_dab();
    const auto end = std::chrono::steady_clock::now();
    state.SetIterationTime(elapsed_us(start, end) * 1e-6);
    leaves_created = result.leaves_added;
    painted.undo();
  }
  state.counters["leaves_created"] = double(leaves_created);
}

BENCHMARK(BM_HugeTriangleDab)
    ->ArgName("edge_over_r")
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Iterations(200)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HugeTriangleDabWarm)
    ->ArgName("edge_over_r")
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Iterations(200)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace shotpaint::bench
