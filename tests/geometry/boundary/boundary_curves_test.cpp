#include "shotpaint/geometry/boundary/boundary_curves.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/boundary/curve_repaint.h"
#include "shotpaint/geometry/boundary/surface_projection.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/io/mesh_io.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint {
namespace {

using test::sample_at;
constexpr double kPi = std::numbers::pi;

// The targets (issue 3), in units of d' (the kernel's edge limit, 0.1 R by
// default) and of the part's bounding-box diagonal.
constexpr double kMaxHausdorff = 0.25;        // d'
constexpr double kMaxSurfaceDistance = 1e-6;  // of the diagonal
// Turning between consecutive segments of the result. Measured: at most
// 2.4 degrees on the plane and sphere, 1.9 on the cylinder, with the default
// 4 traced edges between keys and 8 samples per spline segment.
constexpr double kMaxTurningDegrees = 4.0;
// Near a fixed end (junction, border) of an open curve, within three key
// spacings of it: measured at most 10.8 degrees.
constexpr double kMaxEndTurningDegrees = 15.0;

// An exact boundary: the circle with this centre, unit axis and radius.
struct Circle {
  Vec3 centre;
  Vec3 axis;
  double radius;
  Vec3 across(const Vec3& p) const {  // the part of p - centre across the axis
    const Vec3 v = p - centre;
    return v - v.dot(axis) * axis;
  }
  double distance(const Vec3& p) const {
    return std::hypot((p - centre).dot(axis), across(p).norm() - radius);
  }
  double signed_radial(const Vec3& p) const { return across(p).norm() - radius; }
  Vec3 at(double angle) const {
    const Vec3 u = axis.unitOrthogonal();
    return centre + radius * (std::cos(angle) * u + std::sin(angle) * axis.cross(u));
  }
};

std::size_t segment_count(const std::vector<Vec3>& line, bool closed) {
  return closed ? line.size() : line.size() - 1;
}

double distance_to_polyline(const Vec3& p, const std::vector<Vec3>& line, bool closed) {
  double best = (p - line.front()).squaredNorm();
  for (std::size_t i = 0; i < segment_count(line, closed); ++i) {
    best = std::min(best, point_segment_distance_squared(p, line[i], line[(i + 1) % line.size()]));
  }
  return std::sqrt(best);
}

// Hausdorff distance between a closed polyline and a circle, both sampled
// at most `step` apart; distances to the other one are exact.
double hausdorff(const std::vector<Vec3>& curve, const Circle& c, double step) {
  double worst = 0.0;
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const Vec3& a = curve[i];
    const Vec3& b = curve[(i + 1) % curve.size()];
    const int k = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int j = 0; j < k; ++j) worst = std::max(worst, c.distance(a + (b - a) * (double(j) / k)));
  }
  const int m = static_cast<int>(std::ceil(2.0 * kPi * c.radius / step));
  for (int j = 0; j < m; ++j) {
    worst = std::max(worst, distance_to_polyline(c.at(2.0 * kPi * j / m), curve, true));
  }
  return worst;
}

double mean_signed_radial(const std::vector<Vec3>& points, const Circle& c) {
  double sum = 0.0;
  for (const Vec3& p : points) sum += c.signed_radial(p);
  return sum / double(points.size());
}

double max_turning_degrees(const std::vector<Vec3>& p, bool closed) {
  const std::size_t n = p.size();
  double worst = 0.0;
  for (std::size_t i = closed ? 0 : 1; i < (closed ? n : n - 1); ++i) {
    const Vec3 in = p[i] - p[(i + n - 1) % n];
    const Vec3 out = p[(i + 1) % n] - p[i];
    worst = std::max(worst, std::atan2(in.cross(out).norm(), in.dot(out)) * 180.0 / kPi);
  }
  return worst;
}

// The same, leaving out the vertices within `margin` of either end.
double max_turning_outside(const std::vector<Vec3>& p, double margin) {
  double worst = 0.0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    if ((p[i] - p.front()).norm() < margin || (p[i] - p.back()).norm() < margin) continue;
    const Vec3 in = p[i] - p[i - 1], out = p[i + 1] - p[i];
    worst = std::max(worst, std::atan2(in.cross(out).norm(), in.dot(out)) * 180.0 / kPi);
  }
  return worst;
}

using Vec2 = Eigen::Vector2d;

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Whether segments [a, b] and [c, d] of the plane touch or cross.
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a);
  const double d3 = cross2(d - c, a - c), d4 = cross2(d - c, b - c);
  return ((d1 <= 0 && d2 >= 0) || (d1 >= 0 && d2 <= 0)) &&
         ((d3 <= 0 && d4 >= 0) || (d3 >= 0 && d4 <= 0));
}

// Pairs of non-neighbouring segments of a closed curve that meet, each pair
// looked at in a chart of the surface: chart(p, origin) maps p to the plane,
// near origin (the first segment's start).
std::size_t self_intersections(const std::vector<Vec3>& p,
                               const std::function<Vec2(const Vec3&, const Vec3&)>& chart) {
  const std::size_t n = p.size();
  std::size_t found = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = chart(p[i], p[i]), b = chart(p[(i + 1) % n], p[i]);
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours across the closing segment
      if ((p[j] - p[i]).norm() >
          4.0 * ((p[(i + 1) % n] - p[i]).norm() + (p[(j + 1) % n] - p[j]).norm())) {
        continue;  // too far apart to meet
      }
      if (segments_meet(a, b, chart(p[j], p[i]), chart(p[(j + 1) % n], p[i]))) ++found;
    }
  }
  return found;
}

// Largest distance of the curve (points and segments) from `surface`,
// measured with a BVH the pipeline did not use.
double surface_distance(const TriangleBvh& surface, const std::vector<Vec3>& p, double tolerance) {
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    worst = std::max(worst, surface.closest_point(p[i]).distance);
    worst =
        std::max(worst, segment_surface_distance(surface, p[i], p[(i + 1) % p.size()], tolerance));
  }
  return worst;
}

struct Accuracy {
  double smooth = 0.0;  // Hausdorff distance to the exact circle, in d'
  double raw = 0.0;     // the same for the traced staircase
};

// The checks every closed curve with a known circle gets; returns the figures.
Accuracy check_closed_curve(const SmoothBoundary& b, const Circle& exact, double d_prime,
                            const TriangleBvh& independent_surface, double diagonal,
                            const std::function<Vec2(const Vec3&, const Vec3&)>& chart,
                            const std::string& where) {
  EXPECT_TRUE(b.traced.closed) << where;
  Accuracy a;
  a.smooth = hausdorff(b.points, exact, 0.01 * d_prime) / d_prime;
  a.raw = hausdorff(b.traced.points, exact, 0.01 * d_prime) / d_prime;
  EXPECT_LE(a.smooth, kMaxHausdorff) << where;
  // The staircase is far worse: it runs through vertices inside the tool.
  EXPECT_GT(a.raw, 2.0 * a.smooth) << where;
  EXPECT_LE(b.max_surface_distance, kMaxSurfaceDistance * diagonal) << where;
  EXPECT_LE(surface_distance(independent_surface, b.points, 1e-7 * diagonal),
            kMaxSurfaceDistance * diagonal)
      << where;
  EXPECT_LT(max_turning_degrees(b.points, true), kMaxTurningDegrees) << where;
  EXPECT_EQ(self_intersections(b.points, chart), 0u) << where;
  EXPECT_NEAR(b.length, 2.0 * kPi * exact.radius, 0.5 * d_prime) << where;
  return a;
}

void report(const char* what, double worst_smooth, double best_raw) {
  std::cout << "[ measured ] " << what << ": smooth curve within " << worst_smooth
            << " d' of the exact circle (worst case), traced staircase " << best_raw
            << " d' or more\n";
}

TEST(BoundaryCurves, DabOnAPlaneFollowsTheToolCircle) {
  const TriangleMesh grid = test::flat_grid(40, 4.0);
  const double radius = 0.5, d_prime = 0.1 * radius;
  const TriangleBvh independent(grid);
  auto chart = [](const Vec3& p, const Vec3&) { return Vec2(p.x(), p.y()); };
  double worst = 0.0, best_raw = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 8; ++k) {  // centres at different places relative to the grid
    const Vec3 centre(2.013 + 0.037 * k, 1.987 - 0.021 * k, 0.0);
    PaintedMesh painted(grid);
    painted.paint_stroke(Stroke{0, {sample_at(centre, radius, 1)}});
    const auto curves = smooth_boundaries(extract_leaf_mesh(painted.forest()), painted.surface());
    ASSERT_EQ(curves.size(), 1u);
    EXPECT_EQ(curves[0].traced.left, 1);
    EXPECT_EQ(curves[0].traced.right, 0);
    for (const Vec3& p : curves[0].points) EXPECT_EQ(p.z(), 0.0);
    const Accuracy a =
        check_closed_curve(curves[0], {centre, Vec3::UnitZ(), radius}, d_prime, independent,
                           painted.diagonal(), chart, "centre " + std::to_string(k));
    worst = std::max(worst, a.smooth);
    best_raw = std::min(best_raw, a.raw);
  }
  report("dab on a plane, 8 centres", worst, best_raw);
}

TEST(BoundaryCurves, DabOnASphereFollowsTheIntersectionCircle) {
  const TriangleMesh ball = test::sphere(6);  // 32,768 triangles, radius 1
  const double radius = 0.2, d_prime = 0.1 * radius;
  const TriangleBvh independent(ball);
  double worst = 0.0, best_raw = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 8; ++k) {
    const Vec3 dir = Vec3(0.3 + 0.1 * k, -0.5 + 0.05 * k, 0.81 - 0.13 * k).normalized();
    PaintedMesh painted(ball);
    painted.paint_stroke(Stroke{0, {sample_at(dir, radius, 1)}});
    const auto curves = smooth_boundaries(extract_leaf_mesh(painted.forest()), painted.surface());
    ASSERT_EQ(curves.size(), 1u);
    // |x| = 1 and |x - dir| = radius meet on the plane x.dir = 1 - radius^2 / 2.
    const double h = 1.0 - radius * radius / 2.0;
    const Circle exact{h * dir, dir, std::sqrt(1.0 - h * h)};
    const Vec3 u = dir.unitOrthogonal(), w = dir.cross(u);
    auto chart = [&](const Vec3& p, const Vec3&) { return Vec2(p.dot(u), p.dot(w)); };
    const Accuracy a =
        check_closed_curve(curves[0], exact, d_prime, independent, painted.diagonal(), chart,
                           "direction " + std::to_string(k));
    worst = std::max(worst, a.smooth);
    best_raw = std::min(best_raw, a.raw);
  }
  report("dab on a sphere, 8 directions", worst, best_raw);
}

// A stroke once around the cylinder at height z0, tool centres on the
// surface: the painted band is |z - z0| < radius, bounded by two circles.
std::vector<SmoothBoundary> band_around(const TriangleMesh& mesh, double z0, double radius,
                                        double& diagonal) {
  PaintedMesh painted(mesh);
  Stroke stroke{0, {}};
  for (int i = 0; i <= 180; ++i) {  // 2 degrees apart: chords sag 1.5e-4, far below d'
    const double a = 2.0 * kPi * i / 180;
    stroke.samples.push_back(sample_at(Vec3(std::cos(a), std::sin(a), z0), radius, 1));
  }
  painted.paint_stroke(stroke);
  diagonal = painted.diagonal();
  return smooth_boundaries(extract_leaf_mesh(painted.forest()), painted.surface());
}

// Unrolled around the axis, angles taken relative to the origin's.
Vec2 unrolled(const Vec3& p, const Vec3& origin) {
  double a = std::atan2(p.y(), p.x()) - std::atan2(origin.y(), origin.x());
  a -= 2.0 * kPi * std::round(a / (2.0 * kPi));
  return {a, p.z()};
}

TEST(BoundaryCurves, BandAroundACylinderFollowsBothCircles) {
  // Rows climbing 8 rows per turn, so the band's edges cross rows of leaves.
  const TriangleMesh mesh = test::helical_cylinder(200, 40, 8, 0.05);
  const TriangleBvh independent(mesh);
  const double radius = 0.2, d_prime = 0.1 * radius;
  double worst = 0.0, best_raw = std::numeric_limits<double>::infinity();
  for (double z0 : {0.0137, 0.0031}) {
    double diagonal = 0.0;
    const auto curves = band_around(mesh, z0, radius, diagonal);
    ASSERT_EQ(curves.size(), 2u);
    for (const SmoothBoundary& c : curves) {
      const bool upper = c.traced.points.front().z() > z0;
      const Circle exact{Vec3(0, 0, z0 + (upper ? radius : -radius)), Vec3::UnitZ(), 1.0};
      const Accuracy a =
          check_closed_curve(c, exact, d_prime, independent, diagonal, unrolled,
                             "z0 " + std::to_string(z0) + (upper ? " upper" : " lower"));
      worst = std::max(worst, a.smooth);
      best_raw = std::min(best_raw, a.raw);
    }
  }
  report("band around a cylinder, 2 heights x 2 edges", worst, best_raw);
}

// The limit of what the staircase can say: when the band's edge runs along a
// row of leaves (flat rings), every crossing is the same and the leaves past
// the painted row merged back into base triangles 2.5 d' tall; nothing tells
// where in that row the tool's edge was. The curve then sits within about
// half the likely row (kReachCap in boundary_curves.cpp) of it: measured
// 0.29 d' at z0 = 0.0031, the worst of five heights.
TEST(BoundaryCurves, BandAlongARowOfLeavesIsOffByLessThanARow) {
  const TriangleMesh mesh = test::helical_cylinder(200, 40, 0, 0.05);
  const double radius = 0.2, d_prime = 0.1 * radius, z0 = 0.0031;
  double diagonal = 0.0;
  const auto curves = band_around(mesh, z0, radius, diagonal);
  ASSERT_EQ(curves.size(), 2u);
  for (const SmoothBoundary& c : curves) {
    const bool upper = c.traced.points.front().z() > z0;
    const Circle exact{Vec3(0, 0, z0 + (upper ? radius : -radius)), Vec3::UnitZ(), 1.0};
    const double off = hausdorff(c.points, exact, 0.01 * d_prime) / d_prime;
    EXPECT_LE(off, 0.35) << (upper ? "upper" : "lower");
    EXPECT_LT(max_turning_degrees(c.points, true), kMaxTurningDegrees);
    EXPECT_LE(c.max_surface_distance, kMaxSurfaceDistance * diagonal);
  }
}

// A dab of material 1, and a smaller one erasing (material 0) inside it: the
// hole's boundary has 1 on its left and the erased 0 on its right, so the
// brush painted the right side there.
TEST(BoundaryCurves, PaintedSideChoosesWhereTheCurveSits) {
  const TriangleMesh grid = test::flat_grid(40, 4.0);
  const double big = 1.0, small = 0.4, d_prime = 0.1 * small;
  const Vec3 centre(2.013, 1.987, 0.0);
  PaintedMesh painted(grid);
  painted.paint_stroke(Stroke{0, {sample_at(centre, big, 1)}});
  painted.paint_stroke(Stroke{1, {sample_at(centre, small, 0)}});
  const LeafMesh leaves = extract_leaf_mesh(painted.forest());
  const Circle hole{centre, Vec3::UnitZ(), small};
  auto hole_curve = [&](PaintedSide side) {
    BoundaryOptions options;
    options.painted_side = side;
    for (SmoothBoundary& c : smooth_boundaries(leaves, painted.surface(), options)) {
      if ((c.traced.points.front() - centre).norm() < 0.5 * (big + small)) return c;
    }
    ADD_FAILURE() << "no curve around the hole";
    return SmoothBoundary{};
  };
  const SmoothBoundary right = hole_curve(PaintedSide::kRight);
  const SmoothBoundary left = hole_curve(PaintedSide::kLeft);
  const SmoothBoundary unknown = hole_curve(PaintedSide::kUnknown);
  ASSERT_FALSE(right.points.empty());
  EXPECT_EQ(right.traced.left, 1);
  EXPECT_EQ(right.traced.right, 0);
  // The erased leaves lie wholly inside the small tool: the staircase runs
  // inside its circle, and only kRight moves the curve out onto it.
  EXPECT_LT(mean_signed_radial(right.traced.points, hole), -0.15 * d_prime);
  EXPECT_LE(hausdorff(right.points, hole, 0.01 * d_prime), kMaxHausdorff * d_prime);
  EXPECT_GT(hausdorff(left.points, hole, 0.01 * d_prime), 2.0 * kMaxHausdorff * d_prime);
  EXPECT_LT(mean_signed_radial(unknown.points, hole), -0.15 * d_prime);
  EXPECT_LT(mean_signed_radial(left.points, hole),
            mean_signed_radial(unknown.points, hole) - 0.3 * d_prime);
}

// Chains that end (at the mesh border, at junctions of three materials)
// keep their ends exactly where the trace put them.
TEST(BoundaryCurves, OpenCurvesKeepTheirEnds) {
  PaintedMesh painted(test::flat_grid(40, 4.0));
  painted.paint_stroke(Stroke{0, {sample_at(Vec3(0.1, 2.0, 0), 0.5, 1)}});  // cut by x = 0
  painted.paint_stroke(Stroke{1, {sample_at(Vec3(2.0, 2.0, 0), 0.5, 2)}});
  painted.paint_stroke(Stroke{2, {sample_at(Vec3(2.45, 2.0, 0), 0.4, 3)}});  // overlaps the 2
  const auto curves = smooth_boundaries(extract_leaf_mesh(painted.forest()), painted.surface());
  std::size_t borders = 0, junctions = 0;
  for (const SmoothBoundary& c : curves) {
    if (c.traced.closed) continue;
    borders += (c.traced.start == CurveEnd::kBorder) + (c.traced.end == CurveEnd::kBorder);
    junctions += (c.traced.start == CurveEnd::kJunction) + (c.traced.end == CurveEnd::kJunction);
    EXPECT_LT((c.points.front() - c.traced.points.front()).norm(), 1e-12);
    EXPECT_LT((c.points.back() - c.traced.points.back()).norm(), 1e-12);
    // The ends stay on the staircase while the rest moves off it by a
    // fraction of a leaf (the side correction), so the curve bends more in
    // the last key intervals before a fixed end: measured up to 10.8 degrees
    // within one key spacing of the end, 4.5 within two, 2.8 beyond three.
    double traced_length = 0.0;
    for (std::size_t i = 1; i < c.traced.points.size(); ++i) {
      traced_length += (c.traced.points[i] - c.traced.points[i - 1]).norm();
    }
    const double key_spacing =
        BoundaryOptions{}.auto_spacing_edges * traced_length / double(c.traced.points.size() - 1);
    EXPECT_LT(max_turning_degrees(c.points, false), kMaxEndTurningDegrees);
    EXPECT_LT(max_turning_outside(c.points, 3.0 * key_spacing), kMaxTurningDegrees);
  }
  EXPECT_EQ(borders, 2u);    // the dab cut by the border: one chain, two ends
  EXPECT_EQ(junctions, 6u);  // 3|0, 2|0 and 3|2 chains meet at two junctions
}

// Two segments of one curve that are not neighbours and come closer than eps
// (brute force, for checking the pipeline's own test).
bool self_crossing(const SmoothBoundary& c, double eps) {
  const std::vector<Vec3>& p = c.points;
  const std::size_t n = p.size();
  const std::size_t segments = c.traced.closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    for (std::size_t j = i + 2; j < segments; ++j) {
      if (c.traced.closed && i == 0 && j == segments - 1) continue;
      const Vec3 &a = p[i], &b = p[(i + 1) % n], &x = p[j], &y = p[(j + 1) % n];
      if ((a - y).norm() < eps || (b - x).norm() < eps || (b - y).norm() < eps ||
          (a - x).norm() < eps) {
        continue;  // near-duplicate points, not a crossing
      }
      if (segment_segment_distance_squared(a, b, x, y) < eps * eps) return true;
    }
  }
  return false;
}

// Random dabs of mixed sizes on the real bunny, some touching.
std::vector<std::pair<LeafMesh, std::vector<SmoothBoundary>>> random_bunny_paintings() {
  const TriangleMesh bunny = read_mesh(SHOTPAINT_MESH_DIR "/stanford-bunny.obj");
  std::vector<std::pair<LeafMesh, std::vector<SmoothBoundary>>> out;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    PaintedMesh mesh(bunny);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<std::size_t> vertex(0, bunny.positions.size() - 1);
    std::uniform_real_distribution<double> radius(0.005, 0.03);
    for (int k = 0; k < 30; ++k) {
      StrokeSample s = sample_at(mesh.surface().closest_point(bunny.positions[vertex(rng)]).point,
                                 radius(rng) * mesh.diagonal(), Material(1 + k % 3));
      mesh.paint_stroke(Stroke{k, {s}});
    }
    LeafMesh leaves = extract_leaf_mesh(mesh.forest());
    std::vector<SmoothBoundary> curves = smooth_boundaries(leaves, mesh.surface());
    out.emplace_back(std::move(leaves), std::move(curves));
  }
  return out;
}

// A curve that would cross itself (a tight bend moved out by painted_side, a
// neck narrower than the key spacing) follows the staircase instead.
TEST(BoundaryCurves, CurvesOnRandomPaintingsOfTheBunnyNeverCrossThemselves) {
  std::size_t curves = 0, fallbacks = 0;
  for (const auto& [leaves, result] : random_bunny_paintings()) {
    ASSERT_GT(result.size(), 10u);
    const double eps = 1e-9 * bounding_box(leaves.mesh).diagonal();
    double closest = std::numeric_limits<double>::infinity();
    for (const SmoothBoundary& c : result) {
      EXPECT_FALSE(self_crossing(c, eps));
      fallbacks += c.on_staircase;
      for (std::size_t i = 1; i < c.points.size(); ++i) {
        closest = std::min(closest, (c.points[i] - c.points[i - 1]).norm());
      }
    }
    // Measured 68 to 444 (x 1e-9 of the diagonal); halving towards a junction
    // vertex once left points 0.5 to 2 apart, too close for the repaint.
    const double unit = 1e-9 * bounding_box(leaves.mesh).diagonal();
    std::cout << "  closest consecutive points " << closest / unit << " x 1e-9 of the diagonal\n";
    EXPECT_GT(closest, 10.0 * unit);
    curves += result.size();
  }
  std::cout << "  " << curves << " curves, " << fallbacks << " followed the staircase\n";
}

// Each random painting repaints cleanly to its curves. This failed on the
// first painting ("the curves give the piece ... two materials") while the
// projection could leave points a few 1e-9 apart next to a junction vertex.
TEST(BoundaryCurves, RepaintingToCurvesOfRandomPaintingsSucceeds) {
  for (const auto& [leaves, result] : random_bunny_paintings()) {
    EXPECT_NO_THROW(repaint_to_curves(leaves, result));
  }
}

// Whether two different curves come closer than eps anywhere but at an end
// they share (a junction).
bool curves_cross(const SmoothBoundary& c, const SmoothBoundary& d, double eps) {
  auto ends_meet = [&](const Vec3& a, const Vec3& b, const SmoothBoundary& other) {
    for (const Vec3* e : {&other.points.front(), &other.points.back()}) {
      if (other.traced.closed) break;
      if ((a - *e).norm() < eps || (b - *e).norm() < eps) return true;
    }
    return false;
  };
  const std::size_t nc = c.points.size(), nd = d.points.size();
  for (std::size_t i = 0; i + (c.traced.closed ? 0 : 1) < nc; ++i) {
    const Vec3 &a = c.points[i], &b = c.points[(i + 1) % nc];
    for (std::size_t j = 0; j + (d.traced.closed ? 0 : 1) < nd; ++j) {
      const Vec3 &x = d.points[j], &y = d.points[(j + 1) % nd];
      if (ends_meet(a, b, d) && ends_meet(x, y, c)) continue;
      if (segment_segment_distance_squared(a, b, x, y) < eps * eps) return true;
    }
  }
  return false;
}

// Two touching dabs of materials 1 and 2 give three curves between two
// junctions. A key spacing far longer than the curves makes each of them a
// single span from junction to junction, all on about the same chord: they
// would cross. So they follow the staircase instead, and still repaint.
TEST(BoundaryCurves, CurvesThatWouldCrossFollowTheStaircase) {
  PaintedMesh painted(test::flat_grid(40, 4.0));
  const double r = 0.5, d_prime = 0.1 * r;
  painted.paint_stroke(Stroke{0, {sample_at(Vec3(1.5 + 0.02, 2.013, 0), r, 1)}});
  painted.paint_stroke(Stroke{1, {sample_at(Vec3(2.5 - 0.02, 1.987, 0), r, 2)}});
  const LeafMesh leaves = extract_leaf_mesh(painted.forest());
  BoundaryOptions coarse;
  coarse.spacing = 10.0;
  const std::vector<SmoothBoundary> curves = smooth_boundaries(leaves, painted.surface(), coarse);
  ASSERT_EQ(curves.size(), 3u);
  const double eps = 1e-9 * painted.diagonal();
  for (const SmoothBoundary& c : curves) {
    EXPECT_FALSE(c.traced.closed);
    EXPECT_TRUE(c.on_staircase) << int(c.traced.left) << "|" << int(c.traced.right);
    EXPECT_LE(c.max_raw_distance, d_prime);  // along the staircase, not across it
    EXPECT_FALSE(self_crossing(c, eps));
  }
  for (std::size_t i = 0; i < curves.size(); ++i) {
    for (std::size_t j = i + 1; j < curves.size(); ++j) {
      EXPECT_FALSE(curves_cross(curves[i], curves[j], eps)) << i << " " << j;
    }
  }
  EXPECT_NO_THROW(repaint_to_curves(leaves, curves));

  // With the default spacing the same curves are smooth and need no fallback.
  for (const SmoothBoundary& c : smooth_boundaries(leaves, painted.surface())) {
    EXPECT_FALSE(c.on_staircase);
  }
}

// Two dabs of one material that just touch make a region pinched at a vertex:
// two curves, each leaving that vertex and coming back to it. However long
// the spacing, each keeps enough keys to enclose its lobe (it once collapsed
// to the single junction point).
TEST(BoundaryCurves, CurveLeavingAJunctionAndComingBackKeepsItsLoop) {
  PaintedMesh painted(test::flat_grid(40, 4.0));
  const double r = 0.5;
  painted.paint_stroke(Stroke{0, {sample_at(Vec3(1.5 + 0.0025, 2.013, 0), r, 1)}});
  painted.paint_stroke(Stroke{1, {sample_at(Vec3(2.5 - 0.0025, 1.987, 0), r, 1)}});
  const LeafMesh leaves = extract_leaf_mesh(painted.forest());
  BoundaryOptions coarse;
  coarse.spacing = 10.0;
  const std::vector<SmoothBoundary> curves = smooth_boundaries(leaves, painted.surface(), coarse);
  ASSERT_EQ(curves.size(), 2u);
  for (const SmoothBoundary& c : curves) {
    ASSERT_FALSE(c.traced.closed);
    EXPECT_EQ(c.traced.points.front(), c.traced.points.back());
    EXPECT_GT(c.points.size(), 8u);
    EXPECT_GT(c.length, 2.0 * r);  // three keys round a lobe of radius r
    EXPECT_LE(c.max_raw_distance, r);
  }
  EXPECT_NO_THROW(repaint_to_curves(leaves, curves));
}

// A box's leaves with every leaf facing +z (the top face) made material 1:
// a region filled up to the part's edges, as a CAD face would be.
LeafMesh with_top_filled(const PaintedMesh& painted) {
  LeafMesh leaves = extract_leaf_mesh(painted.forest());
  for (std::size_t t = 0; t < leaves.mesh.triangles.size(); ++t) {
    const Tri& q = leaves.mesh.triangles[t];
    const auto& x = leaves.mesh.positions;
    if ((x[q[1]] - x[q[0]]).cross(x[q[2]] - x[q[0]]).normalized().z() > 0.99)
      leaves.materials[t] = 1;
  }
  return leaves;
}

// Distance from the rim of the top face z = 1 of the box [0, 4] x [0, 2] x [0, 1].
double from_top_rim(const Vec3& p) {
  const double inside = std::min({p.x(), 4.0 - p.x(), p.y(), 2.0 - p.y()});
  return std::hypot(p.z() - 1.0, std::abs(inside));
}

TEST(BoundaryCurves, RegionFilledToAFoldStaysOnIt) {
  const PaintedMesh painted(test::box(Vec3(0, 0, 0), Vec3(4, 2, 1)));
  const LeafMesh leaves = with_top_filled(painted);
  const auto curves = smooth_boundaries(leaves, painted.surface());
  ASSERT_EQ(curves.size(), 1u);
  const SmoothBoundary& c = curves[0];
  EXPECT_TRUE(c.traced.closed);
  for (const Vec3& p : c.points) EXPECT_LT(from_top_rim(p), 1e-12) << p.transpose();
  EXPECT_NEAR(c.length, 12.0, 1e-12);
  EXPECT_EQ(c.edges_on_folds, c.traced.points.size());  // closed: as many edges as points
  // Without the crease rule the curve leaves the top for the sides, as it
  // moves out from any staircase towards where a tool's edge would run.
  BoundaryOptions off;
  off.crease_angle_deg = 180.0;
  double furthest = 0.0;
  const SmoothBoundary smoothed = smooth_boundaries(leaves, painted.surface(), off)[0];
  EXPECT_EQ(smoothed.edges_on_folds, 0u);
  for (const Vec3& p : smoothed.points) {
    furthest = std::max(furthest, from_top_rim(p));
  }
  EXPECT_GT(furthest, 0.05);
}

TEST(BoundaryCurves, DabOverAFilledFacesEdgeIsSmoothedBetweenTheFolds) {
  // The top filled, and a dab of R 0.5 centred on the top's front edge
  // spilling down the front face y = 0: the boundary follows the rim,
  // dips down the front in a half circle and comes back to the rim.
  PaintedMesh painted(test::box(Vec3(0, 0, 0), Vec3(4, 2, 1)));
  const double r = 0.5, d = painted.options().edge_factor * r;
  painted.paint_stroke(Stroke{0, {sample_at(Vec3(2.0, 0.0, 1.0), r, 1)}});
  const auto curves = smooth_boundaries(with_top_filled(painted), painted.surface());
  ASSERT_EQ(curves.size(), 1u);
  std::size_t on_rim = 0, on_front = 0;
  // Where the half circle meets the rim it must end on the staircase,
  // which runs inside the tool's edge by up to a leaf; away from the rim
  // the fit moves it out onto the edge.
  double worst = 0.0, worst_near_rim = 0.0, rim_distance = 0.0;
  for (const Vec3& p : curves[0].points) {
    if (p.z() > 1.0 - 1e-12) {
      ++on_rim;
      rim_distance = std::max(rim_distance, from_top_rim(p));
    } else {
      ++on_front;
      EXPECT_NEAR(p.y(), 0.0, 1e-12) << p.transpose();
      // The tool's edge on the front: the circle of radius r about (2, 0, 1).
      const double off = std::abs(std::hypot(p.x() - 2.0, p.z() - 1.0) - r);
      double& slot = 1.0 - p.z() > 2.0 * d ? worst : worst_near_rim;
      slot = std::max(slot, off);
    }
  }
  EXPECT_GT(on_rim, 10u);
  EXPECT_GT(on_front, 10u);
  EXPECT_LT(rim_distance, 1e-12);
  std::cout << "half circle on the front: furthest from the tool's edge " << worst / d
            << " d' (within 2 d' of the rim: " << worst_near_rim / d << " d')\n";
  EXPECT_LT(worst, kMaxHausdorff * d);
  EXPECT_LT(worst_near_rim, d);
}

TEST(BoundaryCurves, RejectsBadOptions) {
  PaintedMesh painted(test::flat_grid(10, 4.0));
  painted.paint_stroke(Stroke{0, {sample_at(Vec3(2, 2, 0), 0.5, 1)}});
  const LeafMesh leaves = extract_leaf_mesh(painted.forest());
  for (double bad : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    BoundaryOptions spacing;
    spacing.spacing = bad;
    EXPECT_THROW(smooth_boundaries(leaves, painted.surface(), spacing), InvalidInputError) << bad;
    BoundaryOptions tolerance;
    tolerance.surface_tolerance = bad;
    EXPECT_THROW(smooth_boundaries(leaves, painted.surface(), tolerance), InvalidInputError) << bad;
  }
  for (double bad : {0.0, -10.0, 181.0, std::nan("")}) {
    BoundaryOptions crease;
    crease.crease_angle_deg = bad;
    EXPECT_THROW(smooth_boundaries(leaves, painted.surface(), crease), InvalidInputError) << bad;
  }
  BoundaryOptions none;
  none.auto_spacing_edges = 0.0;
  EXPECT_THROW(smooth_boundaries(leaves, painted.surface(), none), InvalidInputError);
  none.spacing = 0.2;  // an explicit spacing needs no automatic one
  EXPECT_EQ(smooth_boundaries(leaves, painted.surface(), none).size(), 1u);
}

}  // namespace
}  // namespace shotpaint
