// Each step of `shotpaint split` on its own, on three CAD parts (the
// generated toothbrush and two of occt-misc's STEP files, see
// split_cases.cpp for the paintings): read, tessellate, paint, filter +
// trace + smooth (smooth_painting_boundaries, as `shotpaint split` runs it),
// split (skin and cut), check, write STEP. Every benchmark
// uses manual time around its step only; what it needs from earlier steps is
// made once per process (or per iteration, untimed, when the step changes
// it). The split benchmarks leave the checks out (the CheckSkin/CheckCut
// benchmarks time them) and report their inner steps as counters (ms). The
// CPU column covers whole iterations, untimed set-up included: read the Time
// column.
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "shotpaint/export/cad/bodies_step.h"
#include "shotpaint/export/cad/brep_split.h"
#include "shotpaint/geometry/boundary/painting_boundaries.h"
#include "split_cases.h"

namespace shotpaint::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// What the later steps start from, made once per part.
struct Prepared {
  BrepPart part;
  TessellatedPart mesh;
  PaintingBoundaries traced;
  std::optional<BrepSplitResult> skin, cut;
};

Prepared& prepared(std::size_t index) {
  static std::map<std::size_t, std::unique_ptr<Prepared>> cache;
  std::unique_ptr<Prepared>& p = cache[index];
  if (!p) {
    const SplitCase& c = split_cases()[index];
    p = std::make_unique<Prepared>();
    p->part = load_case_part(c);
    p->mesh = tessellate(p->part);
    p->traced = smooth_painting_boundaries(*paint_case(c, p->mesh));
  }
  return *p;
}

SplitOptions options_for(std::size_t index, SplitMode mode) {
  SplitOptions o;
  o.mode = mode;
  o.thickness = split_cases()[index].thickness;
  return o;  // cut direction: the region's mean normal, as the CLI's default
}

// A short counter name for each of split_part's inner steps; the checks
// (of the inputs, the skin's thickness, the bodies) are kept apart from the
// split, as bench/split_vs_freecad.py does.
std::string step_key(const std::string& name) {
  const std::pair<const char*, const char*> keys[] = {
      {"checking the part", "check_inputs"},
      {"putting the boundary", "curves"},
      {"splitting the faces", "imprint"},
      {"finding each face", "faces"},
      {"thickening", "thicken"},
      {"cutting faces for", "measurable_faces"},
      {"cutting the", "boolean"},
      {"cutting out", "boolean"},
      {"sweeping", "sweep"},
      {"measuring", "check_thickness"},
      {"checking the bodies", "check_bodies"},
  };
  for (const auto& [prefix, key] : keys) {
    if (name.rfind(prefix, 0) == 0) return key;
  }
  return name;
}
bool is_check(const std::string& key) { return key.rfind("check_", 0) == 0; }

// Runs split_part, timing each inner step; returns seconds per step key.
std::map<std::string, double> timed_split(std::size_t index, SplitMode mode,
                                          std::optional<BrepSplitResult>* keep = nullptr) {
  Prepared& p = prepared(index);
  SplitOptions o = options_for(index, mode);
  std::map<std::string, double> seconds;
  std::string current;
  Clock::time_point started = Clock::now();
  o.on_step = [&](const std::string& name) {
    if (!current.empty()) seconds[current] += seconds_since(started);
    current = step_key(name);
    started = Clock::now();
  };
  BrepSplitResult r =
      split_part(p.part, p.mesh, p.traced.leaves, p.traced.curves, MaterialTable{}, o);
  if (!current.empty()) seconds[current] += seconds_since(started);
  if (keep) *keep = std::move(r);
  return seconds;
}

void bm_read(benchmark::State& state, std::size_t index) {
  for (auto _ : state) {
    const Clock::time_point t = Clock::now();
    BrepPart part = load_case_part(split_cases()[index]);
    state.SetIterationTime(seconds_since(t));
    benchmark::DoNotOptimize(part.face_count());
  }
}

// A fresh part every time: a part meshed once has tighter bounds
// (BRepBndLib uses the triangulation), so the default deflection of a second
// tessellation is finer.
void bm_tessellate(benchmark::State& state, std::size_t index) {
  for (auto _ : state) {
    const BrepPart part = load_case_part(split_cases()[index]);
    const Clock::time_point t = Clock::now();
    TessellatedPart mesh = tessellate(part);
    state.SetIterationTime(seconds_since(t));
    state.counters["triangles"] = double(mesh.mesh.triangles.size());
  }
}

void bm_paint(benchmark::State& state, std::size_t index) {
  const Prepared& p = prepared(index);
  for (auto _ : state) {
    const Clock::time_point t = Clock::now();
    std::unique_ptr<PaintedMesh> painted = paint_case(split_cases()[index], p.mesh);
    state.SetIterationTime(seconds_since(t));
    state.counters["leaves"] = double(painted->forest().leaf_count());
  }
}

void bm_trace(benchmark::State& state, std::size_t index) {
  const Prepared& p = prepared(index);
  for (auto _ : state) {
    std::unique_ptr<PaintedMesh> painted = paint_case(split_cases()[index], p.mesh);
    const Clock::time_point t = Clock::now();
    PaintingBoundaries traced = smooth_painting_boundaries(*painted);
    state.SetIterationTime(seconds_since(t));
    state.counters["curves"] = double(traced.curves.size());
  }
}

// The split without its checks; the inner steps as counters in ms.
void bm_split(benchmark::State& state, std::size_t index, SplitMode mode) {
  Prepared& p = prepared(index);
  for (auto _ : state) {
    std::map<std::string, double> seconds;
    try {
      seconds = timed_split(index, mode, mode == SplitMode::kSkin ? &p.skin : &p.cut);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      break;
    }
    double split = 0.0;
    for (const auto& [key, s] : seconds) {
      if (is_check(key)) continue;
      split += s;
      state.counters[key + "_ms"] = benchmark::Counter(1e3 * s, benchmark::Counter::kAvgIterations);
    }
    state.SetIterationTime(split);
  }
}

// The checks split_part runs: of its inputs, the skin thickness rays (skin
// mode) and check_bodies (validity, closedness, accurate volumes, overlaps).
void bm_check(benchmark::State& state, std::size_t index, SplitMode mode) {
  for (auto _ : state) {
    std::map<std::string, double> seconds;
    try {
      seconds = timed_split(index, mode);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      break;
    }
    double check = 0.0;
    for (const auto& [key, s] : seconds) {
      if (!is_check(key)) continue;
      check += s;
      state.counters[key + "_ms"] = benchmark::Counter(1e3 * s, benchmark::Counter::kAvgIterations);
    }
    state.SetIterationTime(check);
  }
}

void bm_write_step(benchmark::State& state, std::size_t index, SplitMode mode) {
  Prepared& p = prepared(index);
  std::optional<BrepSplitResult>& result = mode == SplitMode::kSkin ? p.skin : p.cut;
  try {
    if (!result) timed_split(index, mode, &result);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const std::filesystem::path file =
      std::filesystem::path(SHOTPAINT_BENCH_TMP) /
      (split_cases()[index].name + (mode == SplitMode::kSkin ? "_skin.step" : "_cut.step"));
  for (auto _ : state) {
    const Clock::time_point t = Clock::now();
    write_bodies_cad(file, result->bodies);
    state.SetIterationTime(seconds_since(t));
  }
  state.counters["bytes"] = double(std::filesystem::file_size(file));
}

const bool registered = [] {
  for (std::size_t i = 0; i < split_cases().size(); ++i) {
    const std::string part = split_cases()[i].name + "/";
    std::vector<benchmark::internal::Benchmark*> all = {
        benchmark::RegisterBenchmark((part + "read").c_str(), bm_read, i),
        benchmark::RegisterBenchmark((part + "tessellate").c_str(), bm_tessellate, i),
        benchmark::RegisterBenchmark((part + "paint").c_str(), bm_paint, i),
        benchmark::RegisterBenchmark((part + "filter_trace_smooth").c_str(), bm_trace, i),
    };
    for (SplitMode mode : {SplitMode::kSkin, SplitMode::kCut}) {
      const std::string m = mode == SplitMode::kSkin ? "skin" : "cut";
      all.push_back(benchmark::RegisterBenchmark((part + "split_" + m).c_str(), bm_split, i, mode));
      all.push_back(benchmark::RegisterBenchmark((part + "check_" + m).c_str(), bm_check, i, mode));
      all.push_back(
          benchmark::RegisterBenchmark((part + "write_step_" + m).c_str(), bm_write_step, i, mode));
    }
    for (benchmark::internal::Benchmark* b : all) {
      b->UseManualTime()->Unit(benchmark::kMillisecond);
    }
  }
  return true;
}();

}  // namespace
}  // namespace shotpaint::bench
