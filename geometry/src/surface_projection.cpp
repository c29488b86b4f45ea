#include "shotpaint/geometry/surface_projection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

// Sampling of segment_surface_distance: samples about half a tolerance apart,
// so (distance to a surface being 1-Lipschitz) the true maximum exceeds the
// sampled one by at most a quarter tolerance; never fewer than 4 intervals,
// so the midpoint and quarter points are always among the samples, and never
// more than 64, so a long segment costs a bounded number of queries.
constexpr std::size_t kMinIntervals = 4;
constexpr std::size_t kMaxIntervals = 64;

void require_tolerance(double tolerance, const char* function) {
  // Written so that NaN fails too.
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
    throw InvalidInputError(std::string(function) +
                            ": tolerance must be positive and finite, got " +
                            std::to_string(tolerance));
  }
}

SurfaceHit closest_or_throw(const TriangleBvh& bvh, const Vec3& p, const char* function) {
  const SurfaceHit hit = bvh.closest_point(p);
  if (!hit.found()) throw InvalidInputError(std::string(function) + ": the mesh has no triangles");
  return hit;
}

std::size_t sample_intervals(double length, double tolerance) {
  const double wanted = std::ceil(2.0 * length / tolerance);
  std::size_t n = wanted >= static_cast<double>(kMaxIntervals) ? kMaxIntervals
                                                               : static_cast<std::size_t>(wanted);
  n = std::max(n, kMinIntervals);
  return (n + 3) / 4 * 4;  // a multiple of 4 keeps the quarter points on the grid
}

// Largest sampled distance along [a, b]; with `stop_above` finite it returns
// as soon as one sample exceeds it (the caller only wants a yes/no then).
double sampled_distance(const TriangleBvh& bvh, const Vec3& a, const Vec3& b, double tolerance,
                        double stop_above, const char* function) {
  const std::size_t n = sample_intervals((b - a).norm(), tolerance);
  auto at = [&](std::size_t k) {
    const double u = static_cast<double>(k) / static_cast<double>(n);
    return closest_or_throw(bvh, a + u * (b - a), function).distance;
  };
  // Midpoint and quarter points first: where a chord leaves a curved surface
  // furthest, so a segment that must be split is usually found in 1-3 queries.
  double worst = 0.0;
  for (std::size_t k : {n / 2, n / 4, 3 * n / 4}) {
    worst = std::max(worst, at(k));
    if (worst > stop_above) return worst;
  }
  for (std::size_t k = 0; k <= n; ++k) {
    if (k == n / 2 || k == n / 4 || k == 3 * n / 4) continue;
    worst = std::max(worst, at(k));
    if (worst > stop_above) return worst;
  }
  return worst;
}

// Whether segment [a, b] between two surface points needs no split. Every
// point of a segment lies within half its length of an end, and the ends are
// on the surface, so a segment no longer than twice the tolerance passes
// without any query; this is also what makes the splitting terminate.
bool segment_fits(const TriangleBvh& bvh, const Vec3& a, const Vec3& b, double tolerance) {
  if ((b - a).norm() <= 2.0 * tolerance) return true;
  return sampled_distance(bvh, a, b, tolerance, tolerance, "project_onto_surface") <= tolerance;
}

struct PendingSegment {
  Vec3 a, b;
  std::size_t depth;
};

// Appends the inner points of the densified segment [a, b] and then b. An
// explicit stack keeps deep splitting (max_depth is the caller's) off the
// call stack; the left half is popped first, so points come out in order.
void densify_segment(const TriangleBvh& bvh, const Vec3& a, const Vec3& b,
                     const ProjectionOptions& options, std::vector<Vec3>& out) {
  std::vector<PendingSegment> stack{{a, b, 0}};
  while (!stack.empty()) {
    const PendingSegment s = stack.back();
    stack.pop_back();
    if (s.depth >= options.max_depth || segment_fits(bvh, s.a, s.b, options.tolerance)) {
      // A midpoint can project onto an end (a chord over a sharp ridge);
      // the repeated point would only make a zero-length segment.
      if (s.b != out.back()) out.push_back(s.b);
      continue;
    }
    const Vec3 m = closest_or_throw(bvh, 0.5 * (s.a + s.b), "project_onto_surface").point;
    stack.push_back({m, s.b, s.depth + 1});
    stack.push_back({s.a, m, s.depth + 1});
  }
}

}  // namespace

ProjectedCurve project_onto_surface(const TriangleBvh& bvh, const std::vector<Vec3>& points,
                                    bool closed, const ProjectionOptions& options) {
  require_tolerance(options.tolerance, "project_onto_surface");
  if (points.empty()) throw InvalidInputError("project_onto_surface: the point list is empty");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw InvalidInputError("project_onto_surface: point " + std::to_string(i) +
                              " is not finite");
    }
  }

  // Two inputs can land on the same surface point (a fold of the curve over
  // a ridge, a closed curve that repeats its start); zero-length segments add
  // nothing, so they are dropped.
  std::vector<Vec3> projected;
  projected.reserve(points.size());
  for (const Vec3& p : points) {
    const Vec3 q = closest_or_throw(bvh, p, "project_onto_surface").point;
    if (projected.empty() || q != projected.back()) projected.push_back(q);
  }
  while (closed && projected.size() > 1 && projected.back() == projected.front()) {
    projected.pop_back();
  }

  ProjectedCurve curve;
  curve.points.push_back(projected.front());
  const std::size_t segments =
      closed && projected.size() > 1 ? projected.size() : projected.size() - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    densify_segment(bvh, projected[i], projected[(i + 1) % projected.size()], options,
                    curve.points);
  }
  if (closed && segments > 0) curve.points.pop_back();  // the loop's last point is its first

  // Measured again on the final curve rather than trusted from the splitting:
  // segments that hit max_depth are reported honestly.
  const std::size_t n = curve.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    curve.max_surface_distance =
        std::max(curve.max_surface_distance,
                 closest_or_throw(bvh, curve.points[i], "project_onto_surface").distance);
  }
  const std::size_t final_segments = closed && n > 1 ? n : n - 1;
  for (std::size_t i = 0; i < final_segments; ++i) {
    curve.max_surface_distance =
        std::max(curve.max_surface_distance,
                 segment_surface_distance(bvh, curve.points[i], curve.points[(i + 1) % n],
                                          options.tolerance));
  }
  return curve;
}

double segment_surface_distance(const TriangleBvh& bvh, const Vec3& a, const Vec3& b,
                                double tolerance) {
  require_tolerance(tolerance, "segment_surface_distance");
  if (!a.allFinite() || !b.allFinite()) {
    throw InvalidInputError("segment_surface_distance: segment end is not finite");
  }
  return sampled_distance(bvh, a, b, tolerance, std::numeric_limits<double>::infinity(),
                          "segment_surface_distance");
}

}  // namespace shotpaint
