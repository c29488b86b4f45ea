#include "shotpaint/geometry/boundary/catmull_rom.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

void require_points(const std::vector<Vec3>& points, const char* function, const char* what) {
  if (points.empty()) throw InvalidInputError(std::string(function) + ": " + what + " is empty");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw InvalidInputError(std::string(function) + ": " + what + " point " + std::to_string(i) +
                              " is not finite");
    }
  }
}

void require_spacing(double spacing, const char* function) {
  // Written so that NaN fails too.
  if (!(spacing > 0.0) || !std::isfinite(spacing)) {
    throw InvalidInputError(std::string(function) + ": spacing must be positive and finite, got " +
                            std::to_string(spacing));
  }
}

// Coincident consecutive keys give zero knot intervals (a division by zero in
// the centripetal form, a zero tangent in the uniform one), so they go. The
// threshold is relative to the curve's size so that it means the same at any
// scale; exact duplicates are caught even when every key is the same point.
std::vector<Vec3> without_duplicates(const std::vector<Vec3>& keys, bool closed) {
  Box3 box;
  for (const Vec3& p : keys) box.extend(p);
  const double eps = 1e-12 * box.diagonal();
  std::vector<Vec3> out;
  out.reserve(keys.size());
  for (const Vec3& p : keys) {
    if (out.empty() || (p - out.back()).norm() > eps) out.push_back(p);
  }
  while (closed && out.size() > 1 && (out.back() - out.front()).norm() <= eps) out.pop_back();
  return out;
}

// Hermite segment from p1 to p2 with the paper's tangents (equation 5).
Vec3 uniform_point(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3, double s) {
  const Vec3 t1 = 0.5 * (p2 - p0);
  const Vec3 t2 = 0.5 * (p3 - p1);
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p1 + (s3 - 2 * s2 + s) * t1 + (-2 * s3 + 3 * s2) * p2 +
         (s3 - s2) * t2;
}

// Barry-Goldman pyramid with knot intervals |P_{i+1} - P_i|^(1/2): the
// parameterisation for which a segment can neither cusp nor self-intersect.
// Needs distinct consecutive points (see without_duplicates).
Vec3 centripetal_point(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3, double s) {
  const double t0 = 0.0;
  const double t1 = t0 + std::sqrt((p1 - p0).norm());
  const double t2 = t1 + std::sqrt((p2 - p1).norm());
  const double t3 = t2 + std::sqrt((p3 - p2).norm());
  const double t = t1 + s * (t2 - t1);
  const Vec3 a1 = ((t1 - t) * p0 + (t - t0) * p1) / (t1 - t0);
  const Vec3 a2 = ((t2 - t) * p1 + (t - t1) * p2) / (t2 - t1);
  const Vec3 a3 = ((t3 - t) * p2 + (t - t2) * p3) / (t3 - t2);
  const Vec3 b1 = ((t2 - t) * a1 + (t - t0) * a2) / (t2 - t0);
  const Vec3 b2 = ((t3 - t) * a2 + (t - t1) * a3) / (t3 - t1);
  return ((t2 - t) * b1 + (t - t1) * b2) / (t2 - t1);
}

// The point at arc length `target` along the polyline whose vertex i sits at
// cumulative length length_at[i]. `segment` carries the search position
// between calls, since targets arrive in increasing order.
Vec3 point_at_length(const std::vector<Vec3>& vertices, const std::vector<double>& length_at,
                     double target, std::size_t& segment) {
  while (segment + 2 < length_at.size() && length_at[segment + 1] < target) ++segment;
  const Vec3& a = vertices[segment];
  const Vec3& b = vertices[(segment + 1) % vertices.size()];
  const double span = length_at[segment + 1] - length_at[segment];
  const double u = span > 0 ? std::clamp((target - length_at[segment]) / span, 0.0, 1.0) : 0.0;
  return a + u * (b - a);
}

}  // namespace

std::vector<Vec3> key_points(const std::vector<Vec3>& polyline, bool closed, double spacing) {
  require_spacing(spacing, "key_points");
  require_points(polyline, "key_points", "polyline");
  const std::size_t m = polyline.size();
  if (m == 1) return polyline;

  // Cumulative length at each vertex; a closed loop gets one more entry for
  // the way back to the first vertex.
  const std::size_t edges = closed ? m : m - 1;
  std::vector<double> length_at(edges + 1, 0.0);
  for (std::size_t i = 0; i < edges; ++i) {
    length_at[i + 1] = length_at[i] + (polyline[(i + 1) % m] - polyline[i]).norm();
  }
  const double length = length_at.back();
  if (length == 0.0) return {polyline.front()};

  // Rounding the interval count (rather than stepping by `spacing` and
  // stopping) spreads the remainder over every interval, so no interval ends
  // up much shorter than the others.
  const auto rounded = static_cast<std::size_t>(std::llround(length / spacing));
  const std::size_t intervals = std::max<std::size_t>(closed ? 3 : 1, rounded);
  const double step = length / static_cast<double>(intervals);

  std::vector<Vec3> keys;
  keys.reserve(intervals + 1);
  keys.push_back(polyline.front());
  std::size_t segment = 0;
  for (std::size_t k = 1; k < intervals; ++k) {
    keys.push_back(point_at_length(polyline, length_at, static_cast<double>(k) * step, segment));
  }
  if (!closed) keys.push_back(polyline.back());
  return keys;
}

std::vector<Vec3> catmull_rom(const std::vector<Vec3>& keys_in, bool closed,
                              const SmoothingOptions& options) {
  require_points(keys_in, "catmull_rom", "key list");
  if (options.samples_per_segment < 1) {
    throw InvalidInputError("catmull_rom: samples_per_segment must be at least 1");
  }
  const std::vector<Vec3> keys = without_duplicates(keys_in, closed);
  const std::size_t n = keys.size();
  if (n == 1) return keys;

  // Open ends get phantom neighbours mirrored through the end keys, so the
  // end tangent follows the first (last) chord.
  auto key = [&](std::ptrdiff_t i) -> Vec3 {
    const auto count = static_cast<std::ptrdiff_t>(n);
    if (closed) return keys[static_cast<std::size_t>(((i % count) + count) % count)];
    if (i < 0) return 2.0 * keys[0] - keys[1];
    if (i >= count) return 2.0 * keys[n - 1] - keys[n - 2];
    return keys[static_cast<std::size_t>(i)];
  };

  const std::size_t segments = closed ? n : n - 1;
  const std::size_t per = options.samples_per_segment;
  std::vector<Vec3> out;
  out.reserve(segments * per + 1);
  for (std::size_t seg = 0; seg < segments; ++seg) {
    const auto i = static_cast<std::ptrdiff_t>(seg);
    const Vec3 p0 = key(i - 1), p1 = key(i), p2 = key(i + 1), p3 = key(i + 2);
    // The key itself rather than the formula's value at s = 0, so the curve
    // passes through it exactly and not merely to rounding.
    out.push_back(p1);
    for (std::size_t j = 1; j < per; ++j) {
      const double s = static_cast<double>(j) / static_cast<double>(per);
      out.push_back(options.kind == CatmullRomKind::kCentripetal
                        ? centripetal_point(p0, p1, p2, p3, s)
                        : uniform_point(p0, p1, p2, p3, s));
    }
  }
  if (!closed) out.push_back(keys.back());
  return out;
}

std::vector<Vec3> smooth_polyline(const std::vector<Vec3>& polyline, bool closed,
                                  const SmoothingOptions& options) {
  return catmull_rom(key_points(polyline, closed, options.spacing), closed, options);
}

}  // namespace shotpaint
