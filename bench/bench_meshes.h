// Meshes and brush paths shared by the benchmarks: the Stanford bunny as read
// from disk, the same bunny refined twice by 1-to-4 midpoint subdivision, and
// a smooth random walk over a surface to drive strokes.
#pragma once

#include <chrono>
#include <cstdint>
#include <ctime>
#include <random>
#include <vector>

#include "shotpaint/geometry/paint/triangle_bvh.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint::bench {

// stanford-bunny.obj (69,451 triangles), read once and cached.
const TriangleMesh& bunny();
// bunny() after two rounds of 1-to-4 midpoint subdivision (1,111,216
// triangles), built once and cached.
const TriangleMesh& subdivided_bunny();

// Splits every triangle into four at its edge midpoints; a midpoint is shared
// by the two triangles of its edge, so the result stays conforming.
TriangleMesh subdivide_midpoint(const TriangleMesh& mesh);

// A brush path on a surface: each step moves `step` along a tangent direction
// that turns by a small random angle, then projects back onto the surface.
class SurfaceWalk {
 public:
  // The mesh and its BVH must outlive the walk.
  SurfaceWalk(const TriangleMesh& mesh, const TriangleBvh& bvh, std::uint32_t seed);
  // Jumps to a random point of a random triangle and picks a new direction.
  Vec3 restart();
  // Advances one step and returns the new point on the surface.
  Vec3 step(double length);
  const Vec3& position() const { return position_; }

 private:
  Vec3 triangle_normal(std::uint32_t triangle) const;
  void set_tangent_direction(const Vec3& normal);

  const TriangleMesh& mesh_;
  const TriangleBvh& bvh_;
  std::mt19937 random_;
  Vec3 position_ = Vec3::Zero();
  Vec3 direction_ = Vec3::UnitX();
  std::uint32_t triangle_ = 0;
};

// Percentiles (nearest rank) of a set of durations, in microseconds.
struct LatencySummary {
  double p50_us = 0.0;
  double p90_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
};
LatencySummary summarize_us(std::vector<double> durations_us);

inline double elapsed_us(std::chrono::steady_clock::time_point start,
                         std::chrono::steady_clock::time_point end) {
  return std::chrono::duration<double, std::micro>(end - start).count();
}

// CPU time of the calling thread. Unlike the wall clock it does not count the
// time the scheduler gives to other processes, which matters on a shared machine.
inline double thread_cpu_us() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return double(now.tv_sec) * 1e6 + double(now.tv_nsec) * 1e-3;
}

}  // namespace shotpaint::bench
