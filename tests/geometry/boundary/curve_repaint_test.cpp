#include "shotpaint/geometry/boundary/curve_repaint.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/boundary/boundary_trace.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/painted_mesh.h"
#include "shotpaint/geometry/primitive_distance.h"

namespace shotpaint {
namespace {

using test::sample_at;

struct Painted {
  LeafMesh leaves;
  std::vector<SmoothBoundary> curves;
  std::size_t base_triangles = 0;
};

// Paints `strokes` on `base` and takes the smooth boundaries, as the command
// line's --repaint does.
Painted paint(const TriangleMesh& base, const std::vector<Stroke>& strokes) {
  PaintedMesh mesh(base);
  for (const Stroke& s : strokes) mesh.paint_stroke(s);
  Painted p;
  p.leaves = extract_leaf_mesh(mesh.forest());
  p.curves = smooth_boundaries(p.leaves, mesh.surface());
  p.base_triangles = base.triangles.size();
  return p;
}

Stroke dab(const Vec3& p, double r, Material m) { return Stroke{0, {sample_at(p, r, m)}}; }

double triangle_area(const TriangleMesh& m, const Tri& t) {
  return 0.5 * (m.positions[t[1]] - m.positions[t[0]])
                   .cross(m.positions[t[2]] - m.positions[t[0]])
                   .norm();
}

double area_of(const LeafMesh& l, const std::function<bool(Material)>& which) {
  double area = 0.0;
  for (std::size_t t = 0; t < l.mesh.triangles.size(); ++t) {
    if (which(l.materials[t])) area += triangle_area(l.mesh, l.mesh.triangles[t]);
  }
  return area;
}
double painted_area(const LeafMesh& l) {
  return area_of(l, [](Material m) { return m != 0; });
}
double material_area(const LeafMesh& l, Material k) {
  return area_of(l, [k](Material m) { return m == k; });
}

// Shoelace area in the z = 0 plane; positive counter-clockwise.
double polygon_area(const std::vector<Vec3>& p) {
  double twice = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3 &a = p[k], &b = p[(k + 1) % p.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice;
}

double distance_to_polyline(const Vec3& x, const std::vector<Vec3>& p, bool closed) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t segments = closed ? p.size() : p.size() - 1;
  for (std::size_t k = 0; k < segments; ++k) {
    best = std::min(best, point_segment_distance_squared(x, p[k], p[(k + 1) % p.size()]));
  }
  return std::sqrt(best);
}

// The output keeps each base triangle's area and names only real bases, and
// no triangle is degenerate.
void expect_same_base_areas(const LeafMesh& in, const LeafMesh& out, std::size_t base_count) {
  ASSERT_EQ(out.materials.size(), out.mesh.triangles.size());
  ASSERT_EQ(out.base_of.size(), out.mesh.triangles.size());
  std::map<std::uint32_t, double> before, after;
  for (std::size_t t = 0; t < in.mesh.triangles.size(); ++t) {
    before[in.base_of[t]] += triangle_area(in.mesh, in.mesh.triangles[t]);
  }
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < out.mesh.triangles.size(); ++t) {
    ASSERT_LT(out.base_of[t], base_count);
    const double a = triangle_area(out.mesh, out.mesh.triangles[t]);
    smallest = std::min(smallest, a);
    after[out.base_of[t]] += a;
  }
  EXPECT_GT(smallest, 0.0);
  ASSERT_EQ(before.size(), after.size());
  for (const auto& [base, area] : before) EXPECT_NEAR(after[base], area, 1e-12 * area) << base;
}

// Traced from the repainted mesh, the boundaries are the smooth curves: every
// traced vertex lies on its curve and every curve point is a traced vertex.
void expect_boundaries_follow(const LeafMesh& out, const std::vector<SmoothBoundary>& curves,
                              double tolerance) {
  const std::vector<BoundaryCurve> traced = trace_boundaries(out);
  ASSERT_EQ(traced.size(), curves.size());
  double worst = 0.0;
  for (const SmoothBoundary& c : curves) {
    const BoundaryCurve* match = nullptr;
    for (const BoundaryCurve& t : traced) {
      if (t.left == c.traced.left && t.right == c.traced.right && t.closed == c.traced.closed &&
          distance_to_polyline(t.points[0], c.points, c.traced.closed) <= tolerance) {
        match = &t;
      }
    }
    ASSERT_NE(match, nullptr) << "no traced boundary follows a curve " << int(c.traced.left) << "|"
                              << int(c.traced.right);
    for (const Vec3& v : match->points) {
      worst = std::max(worst, distance_to_polyline(v, c.points, c.traced.closed));
    }
    for (const Vec3& p : c.points) {
      EXPECT_LE(distance_to_polyline(p, match->points, match->closed), tolerance);
    }
    EXPECT_GT(match->points.size(), c.points.size() / 2);
  }
  std::printf("  traced boundary vertices lie within %.3g of the smooth curves\n", worst);
  EXPECT_LE(worst, tolerance);
}

// On a closed mesh every edge is used twice, once each way.
void expect_closed(const TriangleMesh& m) {
  const test::EdgeCensus c = test::census(m);
  EXPECT_EQ(c.boundary, 0u);
  EXPECT_EQ(c.non_manifold, 0u);
  EXPECT_EQ(c.misoriented, 0u);
}

// A dab of radius R on a plane. After repainting, the painted region is the
// smooth curve's polygon exactly, up to rounding: the pieces tile the plane
// and the boundary runs through the curve's points and along its chords. So
// the repainted area is within 0.5% of pi R^2 exactly when the curve's polygon
// is, which is the smoothing's accuracy (Hausdorff distance h to the circle
// moves the area by at most 2h/R; the issue bounds h by 0.25 d' = R/40, and a
// curve centred on the tool's edge does far better than that bound). The
// jagged painting lacks the leaves the tool's edge cuts and is further off.
TEST(CurveRepaint, DabOnAPlaneBecomesTheSmoothDisc) {
  const double r = 1.5;
  const Painted p = paint(test::flat_grid(8, 8.0), {dab(Vec3(4.1, 3.9, 0), r, 1)});
  ASSERT_EQ(p.curves.size(), 1u);
  ASSERT_TRUE(p.curves[0].traced.closed);
  const RepaintResult result = repaint_to_curves(p.leaves, p.curves);
  EXPECT_GT(result.cut_triangles, p.curves[0].points.size() / 2);

  const double disc = M_PI * r * r;
  const double polygon = polygon_area(p.curves[0].points);
  const double jagged = painted_area(p.leaves);
  const double repainted = painted_area(result.mesh);
  const double jagged_error = std::abs(jagged - disc) / disc;
  const double repainted_error = std::abs(repainted - disc) / disc;
  std::printf(
      "  disc %.6f: jagged %.6f (%.3f%% off), repainted %.6f (%.3f%% off), curve polygon %.6f\n",
      disc, jagged, 100 * jagged_error, repainted, 100 * repainted_error, polygon);
  EXPECT_NEAR(repainted, polygon, 1e-9 * polygon);
  EXPECT_LE(std::abs(repainted - polygon), 0.005 * polygon);
  EXPECT_LE(repainted_error, 0.005);
  EXPECT_GT(jagged_error, 2.0 * repainted_error);

  expect_boundaries_follow(result.mesh, p.curves, 1e-9);
  expect_same_base_areas(p.leaves, result.mesh, p.base_triangles);
  const test::EdgeCensus c = test::census(result.mesh.mesh);
  EXPECT_EQ(c.non_manifold, 0u);
  EXPECT_EQ(c.misoriented, 0u);
  EXPECT_NEAR(c.boundary_length, 32.0, 1e-9);  // the grid's border, untouched
}

// A closed mesh stays closed: every cut point on an edge splits both of its
// triangles, so no edge is left with a T-junction.
TEST(CurveRepaint, SphereDabKeepsTheMeshClosedAndConforming) {
  const TriangleMesh sphere = test::sphere(3);
  const Painted p = paint(sphere, {dab(test::on_surface(sphere, Vec3(0.3, 0.2, 1.0)), 0.45, 2)});
  ASSERT_EQ(p.curves.size(), 1u);
  const RepaintResult result = repaint_to_curves(p.leaves, p.curves);
  EXPECT_GT(result.cut_triangles, 20u);
  expect_closed(p.leaves.mesh);
  expect_closed(result.mesh.mesh);
  expect_same_base_areas(p.leaves, result.mesh, p.base_triangles);
  // Off a plane the curve's segments are chords: the boundary's cut points lie
  // on the surface, within the curve's own surface tolerance of the chords.
  expect_boundaries_follow(result.mesh, p.curves, 2.0 * p.curves[0].max_surface_distance + 1e-12);
  const double jagged = painted_area(p.leaves), repainted = painted_area(result.mesh);
  std::printf("  sphere dab: jagged %.6f, repainted %.6f\n", jagged, repainted);
  EXPECT_GT(repainted, jagged);  // the staircase lies inside the tool's edge
}

TEST(CurveRepaint, TwoRegionsBecomeTheirCurvesPolygons) {
  const Painted p = paint(test::flat_grid(8, 8.0),
                          {dab(Vec3(2.3, 2.6, 0), 1.2, 1), dab(Vec3(5.6, 5.2, 0), 1.0, 3)});
  ASSERT_EQ(p.curves.size(), 2u);
  const RepaintResult result = repaint_to_curves(p.leaves, p.curves);
  for (const SmoothBoundary& c : p.curves) {
    const double polygon = polygon_area(c.points);
    EXPECT_NEAR(material_area(result.mesh, c.traced.left), polygon, 1e-9 * polygon);
    EXPECT_GT(std::abs(material_area(p.leaves, c.traced.left) - polygon), 0.01 * polygon);
  }
  expect_boundaries_follow(result.mesh, p.curves, 1e-9);
  expect_same_base_areas(p.leaves, result.mesh, p.base_triangles);
  EXPECT_EQ(test::census(result.mesh.mesh).misoriented, 0u);
}

// Two overlapping dabs of different paints: three open curves (1|0, 2|0 and
// 2|1) between two junctions, where they must meet exactly.
TEST(CurveRepaint, JunctionOfThreeMaterials) {
  const Painted p = paint(test::flat_grid(8, 8.0),
                          {dab(Vec3(3.4, 4.1, 0), 1.4, 1), dab(Vec3(4.9, 3.8, 0), 1.3, 2)});
  ASSERT_EQ(p.curves.size(), 3u);
  const SmoothBoundary *c10 = nullptr, *c20 = nullptr, *c21 = nullptr;
  for (const SmoothBoundary& c : p.curves) {
    ASSERT_FALSE(c.traced.closed);
    if (c.traced.left == 1 && c.traced.right == 0) c10 = &c;
    if (c.traced.left == 2 && c.traced.right == 0) c20 = &c;
    if (c.traced.left == 2 && c.traced.right == 1) c21 = &c;
  }
  ASSERT_TRUE(c10 && c20 && c21);
  const RepaintResult result = repaint_to_curves(p.leaves, p.curves);
  // Region 2 has both of its curves on the left; region 1 has 1|0 on its left
  // and 2|1 on its right. Joined end to end they close up.
  auto join = [](const SmoothBoundary& a, std::vector<Vec3> b) {
    EXPECT_NEAR((a.points.back() - b.front()).norm(), 0.0, 1e-12);
    EXPECT_NEAR((b.back() - a.points.front()).norm(), 0.0, 1e-12);
    std::vector<Vec3> loop = a.points;
    loop.insert(loop.end(), b.begin() + 1, b.end() - 1);
    return loop;
  };
  const double area2 = polygon_area(join(*c20, c21->points));
  const double area1 = polygon_area(join(*c10, {c21->points.rbegin(), c21->points.rend()}));
  EXPECT_GT(area1, 1.0);
  EXPECT_GT(area2, 1.0);
  EXPECT_NEAR(material_area(result.mesh, 2), area2, 1e-9 * area2);
  EXPECT_NEAR(material_area(result.mesh, 1), area1, 1e-9 * area1);
  expect_boundaries_follow(result.mesh, p.curves, 1e-9);
  expect_same_base_areas(p.leaves, result.mesh, p.base_triangles);
}

// Where a point of the faceted cylinder lies when its facets are unrolled
// into a strip: arc length round the facets.
double unrolled(const Vec3& p, int around) {
  const double step = 2.0 * M_PI / around;
  double angle = std::atan2(p.y(), p.x());
  if (angle < 0.0) angle += 2.0 * M_PI;
  const int k = std::min(static_cast<int>(angle / step), around - 1);
  const Vec3 corner(std::cos(k * step), std::sin(k * step), p.z());
  return k * 2.0 * std::sin(step / 2.0) + (p - corner).norm();
}

// Area of the unrolled strip between a loop round the cylinder and the plane
// z = -1, below every band here.
double area_below(const std::vector<Vec3>& loop, int around) {
  const double perimeter = around * 2.0 * std::sin(M_PI / around);
  double area = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec3 &a = loop[i], &b = loop[(i + 1) % loop.size()];
    double ds = unrolled(b, around) - unrolled(a, around);
    ds -= perimeter * std::round(ds / perimeter);
    area += (0.5 * (a.z() + b.z()) + 1.0) * ds;
  }
  return std::abs(area);
}

// The area of the mesh within distance r of c, integrated numerically: each
// triangle near c is cut into n x n similar pieces, each counted by its centre.
double area_within(const TriangleMesh& m, const Vec3& c, double r, int n) {
  double area = 0.0;
  for (const Tri& t : m.triangles) {
    const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &d = m.positions[t[2]];
    if ((a - c).norm() > 2 * r && (b - c).norm() > 2 * r && (d - c).norm() > 2 * r) continue;
    const Vec3 u = (b - a) / n, v = (d - a) / n;
    const double piece = 0.5 * u.cross(v).norm();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; i + j < n; ++j) {
        const Vec3 o = a + i * u + j * v;
        if ((o + (u + v) / 3.0 - c).norm() <= r) area += piece;  // upright piece
        if (i + j + 1 < n && (o + (2.0 * u + 2.0 * v) / 3.0 - c).norm() <= r) area += piece;
      }
    }
  }
  return area;
}

// A dab on the fine sphere of the accuracy test (BoundaryCurves.DabOnASphere),
// in 24 directions. The tool's region is the mesh within R of the tool's
// centre, measured numerically on the mesh itself (pieces 1/64 of a
// triangle's edge, so the reference is good to a few 1e-4). The issue's
// target, the repainted area within 0.5% of it, is met in most directions
// but NOT all: the curve dips inside where the staircase runs about a traced
// edge deep for a stretch (see docs/boundaries.md). The bounds below guard
// the measured distribution; the jagged painting is about 7% off.
// The spread of relative errors over many placements: the median, the
// worst, and how many are within `target`.
struct Spread {
  double median = 0.0, worst = 0.0;
  int within = 0;
};
Spread spread_of(std::vector<double> errors, double target) {
  std::sort(errors.begin(), errors.end());
  const std::size_t n = errors.size();
  Spread s;
  s.median = n % 2 ? errors[n / 2] : 0.5 * (errors[n / 2 - 1] + errors[n / 2]);
  s.worst = errors.back();
  s.within =
      int(std::count_if(errors.begin(), errors.end(), [&](double e) { return e <= target; }));
  return s;
}

TEST(CurveRepaint, DabOnASphereBecomesTheToolsRegion) {
  const TriangleMesh ball = test::sphere(6);  // 32,768 triangles, radius 1
  const double r = 0.2;
  std::vector<double> errors;
  for (int k = 0; k < 24; ++k) {
    const Vec3 dir =
        k < 4 ? Vec3(0.3 + 0.1 * k, -0.5 + 0.05 * k, 0.81 - 0.13 * k).normalized()
              : Vec3(std::sin(1.7 * k), std::cos(2.3 * k), std::sin(0.9 * k + 0.4)).normalized();
    const double tool = area_within(ball, dir, r, 64);
    const Painted p = paint(ball, {dab(dir, r, 1)});
    ASSERT_EQ(p.curves.size(), 1u);
    const RepaintResult result = repaint_to_curves(p.leaves, p.curves);
    expect_closed(result.mesh.mesh);
    const double jagged = (painted_area(p.leaves) - tool) / tool;
    const double repainted = (painted_area(result.mesh) - tool) / tool;
    EXPECT_GT(std::abs(jagged), 3.0 * std::abs(repainted)) << k;
    errors.push_back(std::abs(repainted));
    std::printf("  sphere dab %d: tool %.6f, jagged %+.3f%%, repainted %+.3f%%\n", k, tool,
                100 * jagged, 100 * repainted);
  }
  const Spread s = spread_of(errors, 0.005);
  std::printf(
      "[ measured ] sphere dab, 24 directions: repainted area off by %.3f%% (median), %.3f%% "
      "(worst); %d of 24 within 0.5%%\n",
      100 * s.median, 100 * s.worst, s.within);
  EXPECT_LE(s.median, 0.004);
  EXPECT_GE(s.within, 16);
  EXPECT_LE(s.worst, 0.02);
}

// The plane dab in 24 positions against the grid: the spread that one
// position (DabOnAPlaneBecomesTheSmoothDisc) does not show.
TEST(CurveRepaint, DabsOnAPlaneAtManyPositions) {
  const double r = 1.5;
  const double disc = M_PI * r * r;
  std::vector<double> errors;
  for (int k = 0; k < 24; ++k) {
    const Vec3 c(4.0 + 0.37 * std::sin(1.3 * k), 4.0 + 0.41 * std::cos(2.1 * k), 0.0);
    const Painted p = paint(test::flat_grid(8, 8.0), {dab(c, r, 1)});
    ASSERT_EQ(p.curves.size(), 1u);
    const RepaintResult result = repaint_to_curves(p.leaves, p.curves);
    const double jagged = std::abs(painted_area(p.leaves) - disc) / disc;
    const double repainted = std::abs(painted_area(result.mesh) - disc) / disc;
    EXPECT_GT(jagged, 3.0 * repainted) << k;
    errors.push_back(repainted);
  }
  const Spread s = spread_of(errors, 0.005);
  std::printf(
      "[ measured ] plane dab, 24 positions: repainted area off by %.3f%% (median), %.3f%% "
      "(worst); %d of 24 within 0.5%%\n",
      100 * s.median, 100 * s.worst, s.within);
  EXPECT_LE(s.median, 0.003);
  EXPECT_GE(s.within, 20);
  EXPECT_LE(s.worst, 0.015);
}

// A band painted once round a cylinder: two loops. The repainted band is the
// strip between the two smooth curves, whose area is measured on the unrolled
// facets (there a segment between neighbouring facets crosses their edge
// where the unrolled line does, so the measure is exact). On each facet the
// swept brush paints exactly |z - z0| <= R, so the tool's band is the facets'
// perimeter times 2R. Returns the repainted band's error relative to that.
struct BandAreas {
  double repainted_error = 0.0, jagged_error = 0.0;
};
BandAreas band_areas(const TriangleMesh& cylinder, int around, double z0, double r) {
  Stroke band{0, {}};
  for (int k = 0; k <= 180; ++k) {  // 2 degrees apart: chords sag 1.5e-4, far below d'
    const double a = 2.0 * M_PI * k / 180.0;
    band.samples.push_back(sample_at(Vec3(std::cos(a), std::sin(a), z0), r, 1));
  }
  const Painted p = paint(cylinder, {band});
  EXPECT_EQ(p.curves.size(), 2u);
  if (p.curves.size() != 2) return {};
  const RepaintResult result = repaint_to_curves(p.leaves, p.curves);
  expect_same_base_areas(p.leaves, result.mesh, p.base_triangles);
  const test::EdgeCensus before = test::census(p.leaves.mesh),
                         after = test::census(result.mesh.mesh);
  EXPECT_EQ(after.non_manifold, 0u);
  EXPECT_EQ(after.misoriented, 0u);
  EXPECT_NEAR(after.boundary_length, before.boundary_length, 1e-9);  // the open ends, untouched
  double tolerance = 0.0;
  for (const SmoothBoundary& c : p.curves) {
    tolerance = std::max(tolerance, 2.0 * c.max_surface_distance);
  }
  // Cut points this close to an edge snap onto it (base edges here are < 0.1).
  expect_boundaries_follow(result.mesh, p.curves,
                           tolerance + RepaintOptions{}.edge_snap_fraction * 0.1);

  const double between =
      std::abs(area_below(p.curves[0].points, around) - area_below(p.curves[1].points, around));
  const double tool = around * 2.0 * std::sin(M_PI / around) * 2.0 * r;
  const double jagged = painted_area(p.leaves), repainted = painted_area(result.mesh);
  EXPECT_NEAR(repainted, between, 1e-9 * between);
  const BandAreas out{std::abs(repainted - tool) / tool, std::abs(jagged - tool) / tool};
  std::printf(
      "  band at z0 = %.4f: tool %.6f, jagged %.6f (%.3f%% off), repainted %.6f (%.3f%% off)\n", z0,
      tool, jagged, 100 * out.jagged_error, repainted, 100 * out.repainted_error);
  return out;
}

// The case: rows that climb round the cylinder, so the band's edges
// cross rows of leaves, as on any mesh not built along the stroke. Target:
// the repainted band within 0.5% of the tool's, and far closer than the
// jagged painting.
TEST(CurveRepaint, BandAroundACylinderIsTheToolsBand) {
  const int around = 200;
  const TriangleMesh cylinder = test::helical_cylinder(around, 40, 8, 0.05);
  for (double z0 : {0.0137, 0.0031}) {
    const BandAreas a = band_areas(cylinder, around, z0, 0.2);
    EXPECT_LE(a.repainted_error, 0.005) << z0;
    EXPECT_GT(a.jagged_error, 2.0 * a.repainted_error) << z0;
  }
}

// The limit (see BoundaryCurves.BandAlongARowOfLeavesIsOffByLessThanARow):
// with flat rings the band's edges run along a row of leaves and the
// staircase cannot say where in the row the tool's edge was. The curve may be
// up to about 0.3 d' off on each side, which could move the area by up to
// 2 * 0.3 d' / 2R = 3% with d' = R/10. The offsets mostly cancel along the
// loop: measured 0.2%, asserted 1%, and much closer than the jagged painting.
TEST(CurveRepaint, BandAlongARowOfLeavesStaysWithinARowsWorth) {
  const int around = 200;
  const TriangleMesh cylinder = test::helical_cylinder(around, 40, 0, 0.05);
  const BandAreas a = band_areas(cylinder, around, 0.0031, 0.2);
  EXPECT_LE(a.repainted_error, 0.01);
  EXPECT_GT(a.jagged_error, 2.0 * a.repainted_error);
}

// Smoothing both sides of a strip one leaf wide can put two curves on one
// line: 2|0 on one side of the strip, 1|0 on the other. The strip has no
// width left, so its material drops out and 2 meets 1 along the line.
TEST(CurveRepaint, CoincidingCurvesSqueezeOutTheStripBetweenThem) {
  LeafMesh leaves;
  leaves.mesh = test::flat_grid(8, 8.0);
  for (const Tri& t : leaves.mesh.triangles) {
    const double x =
        (leaves.mesh.positions[t[0]] + leaves.mesh.positions[t[1]] + leaves.mesh.positions[t[2]])
            .x() /
        3.0;
    leaves.materials.push_back(x < 4.0 ? 1 : x < 5.0 ? 0 : 2);
    leaves.base_of.push_back(static_cast<std::uint32_t>(leaves.base_of.size()));
  }
  std::vector<SmoothBoundary> curves;
  for (const BoundaryCurve& traced : trace_boundaries(leaves)) {
    SmoothBoundary c;
    c.traced = traced;
    // 2 on the left walks down the strip's middle, 1 on the left walks up it.
    const bool down = traced.left == 2;
    for (int k = 0; k <= 16; ++k) c.points.emplace_back(4.5, down ? 8.0 - 0.5 * k : 0.5 * k, 0.0);
    curves.push_back(c);
  }
  ASSERT_EQ(curves.size(), 2u);
  const RepaintResult result = repaint_to_curves(leaves, curves);
  EXPECT_NEAR(material_area(result.mesh, 0), 0.0, 1e-12);
  EXPECT_NEAR(material_area(result.mesh, 1), 36.0, 1e-9);
  EXPECT_NEAR(material_area(result.mesh, 2), 28.0, 1e-9);
  const std::vector<BoundaryCurve> after = trace_boundaries(result.mesh);
  ASSERT_EQ(after.size(), 1u);
  EXPECT_EQ(after[0].left, 2);
  EXPECT_EQ(after[0].right, 1);
  for (const Vec3& v : after[0].points) EXPECT_NEAR(v.x(), 4.5, 1e-12);
}

TEST(CurveRepaint, NoCurvesLeaveTheMeshAsItWas) {
  const Painted p = paint(test::flat_grid(4, 4.0), {dab(Vec3(2.1, 1.9, 0), 0.8, 1)});
  const RepaintResult result = repaint_to_curves(p.leaves, {});
  EXPECT_EQ(result.cut_triangles, 0u);
  EXPECT_EQ(result.mesh.mesh.triangles, p.leaves.mesh.triangles);
  EXPECT_EQ(result.mesh.materials, p.leaves.materials);
  EXPECT_EQ(result.mesh.mesh.positions.size(), p.leaves.mesh.positions.size());
}

TEST(CurveRepaint, PointOffTheSurfaceIsRefused) {
  Painted p = paint(test::flat_grid(8, 8.0), {dab(Vec3(4.1, 3.9, 0), 1.5, 1)});
  ASSERT_EQ(p.curves.size(), 1u);
  p.curves[0].points[5].z() += 0.5;
  try {
    repaint_to_curves(p.leaves, p.curves);
    FAIL() << "a point 0.5 above the plane was accepted";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("point 5"), std::string::npos) << e.what();
  }
}

TEST(CurveRepaint, CrossingCurvesAreRefused) {
  Painted p = paint(test::flat_grid(8, 8.0), {dab(Vec3(4.1, 3.9, 0), 1.5, 1)});
  ASSERT_EQ(p.curves.size(), 1u);
  SmoothBoundary shifted = p.curves[0];
  for (Vec3& q : shifted.points) q.x() += 0.7;
  p.curves.push_back(shifted);
  EXPECT_THROW(repaint_to_curves(p.leaves, p.curves), InvalidInputError);
}

TEST(CurveRepaint, BadOptionsAndArraysAreRefused) {
  const Painted p = paint(test::flat_grid(4, 4.0), {dab(Vec3(2.1, 1.9, 0), 0.8, 1)});
  RepaintOptions o;
  o.snap_fraction = std::nan("");
  EXPECT_THROW(repaint_to_curves(p.leaves, p.curves, o), InvalidInputError);
  o = RepaintOptions{};
  o.surface_fraction = 0.0;
  EXPECT_THROW(repaint_to_curves(p.leaves, p.curves, o), InvalidInputError);
  LeafMesh short_materials = p.leaves;
  short_materials.materials.pop_back();
  EXPECT_THROW(repaint_to_curves(short_materials, p.curves), InvalidInputError);
  std::vector<SmoothBoundary> bad = p.curves;
  bad[0].traced.vertices[0] = 1u << 30;
  EXPECT_THROW(repaint_to_curves(p.leaves, bad), InvalidInputError);
}

}  // namespace
}  // namespace shotpaint
