// Region boundaries on a large painting: the 1.1M-triangle subdivided bunny
// with 50 dabs (R_tool = 2 % of the diagonal, materials 1, 2, 3 in turn) at
// points spread out by farthest-point sampling. Each stage of the boundary
// pipeline is timed on its own, and the whole of it as `shotpaint boundary`
// runs it (smooth_painting_boundaries): corner filter (taken back after),
// leaf mesh, then trace + smooth + project. The painting is made once
// per process and not timed.
#include <benchmark/benchmark.h>

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bench_meshes.h"
#include "shotpaint/geometry/boundary/boundary_curves.h"
#include "shotpaint/geometry/boundary/boundary_trace.h"
#include "shotpaint/geometry/boundary/corner_filter.h"
#include "shotpaint/geometry/boundary/curve_repaint.h"
#include "shotpaint/geometry/boundary/painting_boundaries.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint::bench {
namespace {

constexpr int kRegions = 50;
constexpr double kRadiusFraction = 0.02;  // of the bounding-box diagonal

// `count` vertices of `mesh`, each the farthest from those already picked.
std::vector<Vec3> spread_points(const TriangleMesh& mesh, int count) {
  std::vector<double> nearest(mesh.positions.size(), std::numeric_limits<double>::infinity());
  std::vector<Vec3> picked;
  std::size_t next = 0;
  for (int k = 0; k < count; ++k) {
    picked.push_back(mesh.positions[next]);
    std::size_t farthest = 0;
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      nearest[v] = std::min(nearest[v], (mesh.positions[v] - picked.back()).squaredNorm());
      if (nearest[v] > nearest[farthest]) farthest = v;
    }
    next = farthest;
  }
  return picked;
}

struct Scene {
  PaintedMesh painted;
  LeafMesh leaves;
  explicit Scene(const TriangleMesh& mesh) : painted(mesh) {
    const double radius = kRadiusFraction * painted.diagonal();
    const std::vector<Vec3> centres = spread_points(bunny(), kRegions);
    for (int k = 0; k < kRegions; ++k) {
      StrokeSample s;
      s.position = painted.surface().closest_point(centres[std::size_t(k)]).point;
      s.radius = radius;
      s.material = Material(1 + k % 3);
      painted.paint_stroke(Stroke{k, {s}});
    }
    leaves = extract_leaf_mesh(painted.forest());
  }
};

// The pipeline settles its painting first, so it takes a mutable one; the
// painting is settled already and the pipeline changes nothing in it.
Scene& mutable_scene() {
  static Scene s(subdivided_bunny());
  return s;
}
const Scene& scene() { return mutable_scene(); }

void count_curves(benchmark::State& state, const std::vector<SmoothBoundary>& curves) {
  std::size_t traced = 0, points = 0, on_folds = 0, curves_on_folds = 0;
  double surface = 0.0, raw = 0.0;
  for (const SmoothBoundary& c : curves) {
    on_folds += c.edges_on_folds;
    curves_on_folds += c.edges_on_folds > 0;
    traced += c.traced.points.size();
    points += c.points.size();
    surface = std::max(surface, c.max_surface_distance);
    raw = std::max(raw, c.max_raw_distance);
  }
  state.counters["curves"] = double(curves.size());
  state.counters["traced_points"] = double(traced);
  state.counters["smooth_points"] = double(points);
  state.counters["edges_on_folds"] = double(on_folds);
  state.counters["curves_on_folds"] = double(curves_on_folds);
  state.counters["max_surface_dist_rel"] = surface / scene().painted.diagonal();
  state.counters["max_raw_dist_rel"] = raw / scene().painted.diagonal();
}

void BM_ExtractLeafMesh(benchmark::State& state) {
  const Scene& s = scene();
  for (auto _ : state) benchmark::DoNotOptimize(extract_leaf_mesh(s.painted.forest()));
  state.counters["leaves"] = double(s.leaves.mesh.triangles.size());
}

void BM_TraceBoundaries(benchmark::State& state) {
  const Scene& s = scene();
  std::size_t curves = 0, points = 0;
  for (auto _ : state) {
    const std::vector<BoundaryCurve> traced = trace_boundaries(s.leaves);
    curves = traced.size();
    points = 0;
    for (const BoundaryCurve& c : traced) points += c.points.size();
  }
  state.counters["curves"] = double(curves);
  state.counters["traced_points"] = double(points);
}

void BM_FilterSharpCorners(benchmark::State& state) {
  const Scene& s = scene();
  CornerFilterResult result;
  for (auto _ : state) {
    state.PauseTiming();
    std::optional<SubdivisionForest> forest(s.painted.forest());
    state.ResumeTiming();
    result = filter_sharp_corners(*forest);
    state.PauseTiming();
    forest.reset();  // neither copying nor freeing it is the filter's cost
    state.ResumeTiming();
  }
  state.counters["reverted"] = double(result.reverted);
  state.counters["filled"] = double(result.filled);
  state.counters["passes"] = double(result.passes);
}

// Includes its own trace_boundaries call (smooth_boundaries traces).
void BM_SmoothBoundaries(benchmark::State& state) {
  const Scene& s = scene();
  std::vector<SmoothBoundary> curves;
  for (auto _ : state) curves = smooth_boundaries(s.leaves, s.painted.surface());
  count_curves(state, curves);
}

// What `shotpaint boundary` does after loading, without writing files: the
// kernel's one pipeline, smooth_painting_boundaries. Its corner filter is
// taken back after the leaves are out, so the painting is the same every
// iteration; taking it back is part of the timed work, as of the command's.
void BM_BoundaryPipeline(benchmark::State& state) {
  Scene& s = mutable_scene();
  std::vector<SmoothBoundary> curves;
  // Thread CPU time per stage, summed over iterations: the filter stage is
  // filter + merge + leaf mesh + taking back, the smooth stage trace + smooth + project.
  double filter_us = 0.0, smooth_us = 0.0;
  for (auto _ : state) {
    double started = thread_cpu_us();
    double* stage = nullptr;
    auto on_step = [&](const std::string& name) {
      const double now = thread_cpu_us();
      if (stage) *stage += now - started;
      stage = name == "filtering sharp corners" ? &filter_us : &smooth_us;
      started = now;
    };
    std::optional<PaintingBoundaries> result = smooth_painting_boundaries(s.painted, {}, on_step);
    if (stage) *stage += thread_cpu_us() - started;
    state.PauseTiming();  // freeing the leaves is not the pipeline's work
    curves = std::move(result->curves);
    result.reset();
    state.ResumeTiming();
  }
  count_curves(state, curves);
  const double n = double(state.iterations());
  state.counters["cpu_filter_ms"] = filter_us / n / 1e3;
  state.counters["cpu_smooth_ms"] = smooth_us / n / 1e3;
}

// Repainting to the smooth curves: state.range(0) curves (the first ones)
// cut into the 1.1M-leaf mesh; the output copy of the mesh is included.
void BM_RepaintToCurves(benchmark::State& state) {
  const Scene& s = scene();
  std::vector<SmoothBoundary> curves = smooth_boundaries(s.leaves, s.painted.surface());
  curves.resize(std::min(curves.size(), std::size_t(state.range(0))));
  std::size_t cut = 0;
  try {
    for (auto _ : state) cut = repaint_to_curves(s.leaves, curves).cut_triangles;
  } catch (const Error& e) {
    state.SkipWithError(e.what());
    return;
  }
  state.counters["curves"] = double(curves.size());
  state.counters["cut_triangles"] = double(cut);
}

BENCHMARK(BM_ExtractLeafMesh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TraceBoundaries)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FilterSharpCorners)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SmoothBoundaries)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BoundaryPipeline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RepaintToCurves)->ArgName("curves")->Arg(1)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace shotpaint::bench
