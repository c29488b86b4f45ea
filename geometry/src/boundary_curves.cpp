#include "shotpaint/geometry/boundary_curves.h"

#include <cmath>
#include <string>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/surface_projection.h"

namespace shotpaint {
namespace {

double polyline_length(const std::vector<Vec3>& p, bool closed) {
  double length = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) length += (p[i] - p[i - 1]).norm();
  if (closed && p.size() > 2) length += (p.front() - p.back()).norm();
  return length;
}

// The traced polyline as degenerate triangles (a, b, b), so the triangle BVH's
// closest-point query measures distance to the polyline.
TriangleMesh segments_as_triangles(const std::vector<Vec3>& p, bool closed) {
  TriangleMesh m;
  m.positions = p;
  const std::size_t n = p.size();
  const std::size_t segments = closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const auto a = static_cast<std::uint32_t>(i), b = static_cast<std::uint32_t>((i + 1) % n);
    m.triangles.push_back({a, b, b});
  }
  if (m.triangles.empty()) m.triangles.push_back({0, 0, 0});
  return m;
}

void check(double value, const char* what) {
  if (!std::isfinite(value) || value < 0.0) {
    throw InvalidInputError(std::string(what) + " must be a non-negative number, got " +
                            std::to_string(value));
  }
}

}  // namespace

std::vector<SmoothBoundary> smooth_boundaries(const LeafMesh& leaves, const TriangleBvh& surface,
                                              const BoundaryOptions& options) {
  check(options.spacing, "the key-point spacing");
  check(options.surface_tolerance, "the surface tolerance");
  check(options.auto_spacing_edges, "the automatic spacing factor");
  ProjectionOptions projection;
  projection.tolerance = options.surface_tolerance > 0.0
                             ? options.surface_tolerance
                             : 1e-6 * bounding_box(leaves.mesh).diagonal();
  std::vector<SmoothBoundary> out;
  for (BoundaryCurve& traced : trace_boundaries(leaves)) {
    SmoothBoundary b;
    const double raw_length = polyline_length(traced.points, traced.closed);
    const std::size_t edges = traced.closed ? traced.points.size() : traced.points.size() - 1;
    SmoothingOptions smoothing;
    smoothing.kind = options.kind;
    smoothing.samples_per_segment = options.samples_per_segment;
    smoothing.spacing = options.spacing > 0.0
                            ? options.spacing
                            : options.auto_spacing_edges * raw_length / double(std::max<std::size_t>(edges, 1));
    const std::vector<Vec3> smooth = smooth_polyline(traced.points, traced.closed, smoothing);
    ProjectedCurve projected = project_onto_surface(surface, smooth, traced.closed, projection);
    b.points = std::move(projected.points);
    b.max_surface_distance = projected.max_surface_distance;
    b.length = polyline_length(b.points, traced.closed);
    const TriangleMesh raw = segments_as_triangles(traced.points, traced.closed);
    const TriangleBvh raw_bvh(raw);
    for (const Vec3& p : b.points) {
      b.max_raw_distance = std::max(b.max_raw_distance, raw_bvh.closest_point(p).distance);
    }
    b.traced = std::move(traced);
    out.push_back(std::move(b));
  }
  return out;
}

}  // namespace shotpaint
