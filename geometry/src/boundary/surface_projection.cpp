#include "shotpaint/geometry/boundary/surface_projection.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/primitive_distance.h"

namespace shotpaint {
namespace {

constexpr std::uint32_t kNoVertex = 0xFFFFFFFFu;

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

// Largest sampled distance along [a, b]. The midpoint and quarter points come
// first: a chord leaves a curved surface furthest there.
double sampled_distance(const TriangleBvh& bvh, const Vec3& a, const Vec3& b, double tolerance) {
  const std::size_t n = sample_intervals((b - a).norm(), tolerance);
  auto at = [&](std::size_t k) {
    const double u = static_cast<double>(k) / static_cast<double>(n);
    return closest_or_throw(bvh, a + u * (b - a), "segment_surface_distance").distance;
  };
  double worst = 0.0;
  for (std::size_t k : {n / 2, n / 4, 3 * n / 4}) worst = std::max(worst, at(k));
  for (std::size_t k = 0; k <= n; ++k) {
    if (k == n / 2 || k == n / 4 || k == 3 * n / 4) continue;
    worst = std::max(worst, at(k));
  }
  return worst;
}

// The walk. Sampling each segment at tolerance/2 spacing and halving it
// until the samples were close enough (the first implementation) was about
// 10x slower on the 50 curves of the 1.1M-triangle benchmark and only within
// tolerance. Here a segment whose ends lie in triangles sharing an edge gets
// one point on that edge where the chord passes closest: both halves lie in
// one triangle, so on the surface to rounding, with one point per edge
// crossed. Only ends in triangles sharing no edge need halving.
struct SurfacePoint {
  Vec3 point;
  std::uint32_t triangle;
};

SurfacePoint on_surface(const TriangleBvh& bvh, const Vec3& p) {
  const SurfaceHit hit = closest_or_throw(bvh, p, "project_onto_surface");
  return {hit.point, hit.triangle};
}

// Parameter in [0, 1] along edge [p, q] of its point closest to segment [a, b].
double closest_on_edge(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b) {
  const Vec3 e = q - p, d = b - a, r = p - a;
  const double ee = e.dot(e), dd = d.dot(d), ed = e.dot(d), er = e.dot(r), dr = d.dot(r);
  if (ee <= 0.0) return 0.0;
  if (dd <= 0.0) return std::clamp(-er / ee, 0.0, 1.0);
  // Minimise |p + s e - (a + t d)|^2: for a given s the best t is (ed s + dr) / dd.
  const double denom = ee * dd - ed * ed;
  double s = denom > 1e-14 * ee * dd ? std::clamp((ed * dr - er * dd) / denom, 0.0, 1.0) : 0.0;
  const double t = (ed * s + dr) / dd;
  if (t < 0.0)
    s = std::clamp(-er / ee, 0.0, 1.0);
  else if (t > 1.0)
    s = std::clamp((ed - er) / ee, 0.0, 1.0);
  return s;
}

// The edge two triangles share, as vertex ids, if they share one.
bool shared_edge(const Tri& x, const Tri& y, std::uint32_t& p, std::uint32_t& q) {
  int found = 0;
  for (std::uint32_t v : x) {
    if (v == y[0] || v == y[1] || v == y[2]) (found++ == 0 ? p : q) = v;
  }
  return found == 2;
}

// Whether x lies in the triangle, to rounding. A point on a vertex or edge
// lies in every triangle there, of which the BVH names just one.
bool lies_in(const TriangleMesh& mesh, std::uint32_t triangle, const Vec3& x) {
  const Tri& t = mesh.triangles[triangle];
  const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
  const double size =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return closest_point_on_triangle(x, a, b, c).distance_squared <= 1e-24 * size;
}

double plane_distance(const TriangleMesh& mesh, std::uint32_t triangle, const Vec3& x) {
  const Tri& t = mesh.triangles[triangle];
  const Vec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
  const Vec3 n = (b - a).cross(c - a);
  const double len = n.norm();
  const Vec3 unit = len > 0.0 ? Vec3(n / len) : Vec3::Zero();
  return std::abs(unit.dot(x - a));
}

// The vertex two triangles share, or kNoVertex (the last one if they share more).
std::uint32_t shared_vertex(const Tri& x, const Tri& y) {
  std::uint32_t shared = kNoVertex;
  for (std::uint32_t v : x) {
    if (v == y[0] || v == y[1] || v == y[2]) shared = v;
  }
  return shared;
}

void check_points(const std::vector<Vec3>& points) {
  if (points.empty()) throw InvalidInputError("project_onto_surface: the point list is empty");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw InvalidInputError("project_onto_surface: point " + std::to_string(i) +
                              " is not finite");
    }
  }
}

}  // namespace

ProjectedCurve project_onto_surface(const TriangleBvh& bvh, const std::vector<Vec3>& curve,
                                    bool closed, const ProjectionOptions& options) {
  require_tolerance(options.tolerance, "project_onto_surface");
  check_points(curve);
  const TriangleMesh& mesh = bvh.mesh();
  // Two inputs can land on the same surface point (a fold over a ridge, a
  // closed curve repeating its start); zero-length segments add nothing.
  std::vector<SurfacePoint> points;
  points.reserve(curve.size());
  for (const Vec3& p : curve) {
    const SurfacePoint sp = on_surface(bvh, p);
    if (points.empty() || sp.point != points.back().point) points.push_back(sp);
  }
  while (closed && points.size() > 1 && points.back().point == points.front().point)
    points.pop_back();

  ProjectedCurve out;
  out.points.reserve(2 * points.size());
  out.points.push_back(points.front().point);
  double worst = plane_distance(mesh, points.front().triangle, points.front().point);
  struct Pending {
    SurfacePoint a, b;
    std::size_t depth;
  };
  // An explicit stack keeps deep halving off the call stack; the left half
  // is popped first, so points come out in order.
  std::vector<Pending> stack;
  auto emit = [&](const SurfacePoint& p) {
    if (p.point != out.points.back()) out.points.push_back(p.point);
    worst = std::max(worst, plane_distance(mesh, p.triangle, p.point));
  };
  const std::size_t segments = closed && points.size() > 1 ? points.size() : points.size() - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    stack.push_back({points[i], points[(i + 1) % points.size()], 0});
    while (!stack.empty()) {
      const Pending s = stack.back();
      stack.pop_back();
      std::uint32_t p = 0, q = 0;
      if (s.a.triangle == s.b.triangle || lies_in(mesh, s.b.triangle, s.a.point) ||
          lies_in(mesh, s.a.triangle, s.b.point)) {
        // One triangle holds both ends, so the chord too. (Without the second
        // test, a segment from a vertex into a fan triangle not beside the one
        // the vertex was found in is halved towards the vertex until the
        // depth limit, leaving points a few 1e-9 apart.)
        emit(s.b);
      } else if (shared_edge(mesh.triangles[s.a.triangle], mesh.triangles[s.b.triangle], p, q)) {
        const Vec3& ep = mesh.positions[p];
        const Vec3& eq = mesh.positions[q];
        const Vec3 x = ep + closest_on_edge(ep, eq, s.a.point, s.b.point) * (eq - ep);
        // An end already on the shared edge is the crossing itself; a copy
        // a rounding error away would only make a zero-length segment.
        const double negligible = 1e-9 * (s.b.point - s.a.point).norm();
        if ((x - s.a.point).norm() > negligible && (x - s.b.point).norm() > negligible) {
          emit({x, s.a.triangle});
          worst = std::max(worst, plane_distance(mesh, s.b.triangle, x));
        }
        emit(s.b);
      } else {
        const SurfacePoint m = on_surface(bvh, 0.5 * (s.a.point + s.b.point));
        if (s.depth >= options.max_depth || m.point == s.a.point || m.point == s.b.point) {
          // Left unresolved: typically a chord through a saddle vertex, whose
          // midpoints keep landing on one side. Through the shared vertex the
          // path stays on the surface; otherwise the segment is measured.
          const std::uint32_t shared =
              shared_vertex(mesh.triangles[s.a.triangle], mesh.triangles[s.b.triangle]);
          if (shared != kNoVertex) {
            emit({mesh.positions[shared], s.a.triangle});
          } else {
            worst = std::max(
                worst, segment_surface_distance(bvh, s.a.point, s.b.point, options.tolerance));
          }
          emit(s.b);
          continue;
        }
        stack.push_back({m, s.b, s.depth + 1});
        stack.push_back({s.a, m, s.depth + 1});
      }
    }
  }
  if (closed && out.points.size() > 1 && out.points.back() == out.points.front())
    out.points.pop_back();
  out.max_surface_distance = worst;
  return out;
}

double segment_surface_distance(const TriangleBvh& bvh, const Vec3& a, const Vec3& b,
                                double tolerance) {
  require_tolerance(tolerance, "segment_surface_distance");
  if (!a.allFinite() || !b.allFinite()) {
    throw InvalidInputError("segment_surface_distance: segment end is not finite");
  }
  return sampled_distance(bvh, a, b, tolerance);
}

}  // namespace shotpaint
