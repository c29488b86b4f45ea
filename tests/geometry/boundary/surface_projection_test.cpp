#include "shotpaint/geometry/boundary/surface_projection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <string>

#include "geometry/expect_error.h"
#include "geometry/test_meshes.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/primitive_distance.h"

namespace shotpaint {
namespace {

constexpr double kPi = std::numbers::pi;

// Icosahedron with every triangle split into four `levels` times, vertices
// pushed onto the sphere of radius r about the origin.
TriangleMesh icosphere(int levels, double r) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  for (const Vec3& p : {Vec3(-1, g, 0), Vec3(1, g, 0), Vec3(-1, -g, 0), Vec3(1, -g, 0),
                        Vec3(0, -1, g), Vec3(0, 1, g), Vec3(0, -1, -g), Vec3(0, 1, -g),
                        Vec3(g, 0, -1), Vec3(g, 0, 1), Vec3(-g, 0, -1), Vec3(-g, 0, 1)}) {
    m.positions.push_back(r * p.normalized());
  }
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      if (auto it = midpoints.find(key); it != midpoints.end()) return it->second;
      m.positions.push_back(r * (m.positions[a] + m.positions[b]).normalized());
      const auto v = static_cast<std::uint32_t>(m.positions.size() - 1);
      midpoints.emplace(key, v);
      return v;
    };
    std::vector<Tri> next;
    for (const Tri& t : m.triangles) {
      const std::uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]),
                          ca = midpoint(t[2], t[0]);
      next.insert(next.end(), {{t[0], ab, ca}, {ab, t[1], bc}, {ca, bc, t[2]}, {ab, bc, ca}});
    }
    m.triangles = std::move(next);
  }
  return m;
}

// Open tube of radius r about the z axis from z = 0 to z = height.
TriangleMesh cylinder(double r, double height, std::uint32_t around, std::uint32_t rings) {
  TriangleMesh m;
  for (std::uint32_t j = 0; j <= rings; ++j) {
    for (std::uint32_t i = 0; i < around; ++i) {
      const double a = 2 * kPi * i / around;
      m.positions.emplace_back(r * std::cos(a), r * std::sin(a), height * j / rings);
    }
  }
  for (std::uint32_t j = 0; j < rings; ++j) {
    for (std::uint32_t i = 0; i < around; ++i) {
      const std::uint32_t a = j * around + i, b = j * around + (i + 1) % around;
      m.triangles.push_back({a, b, b + around});
      m.triangles.push_back({a, b + around, a + around});
    }
  }
  return m;
}

// Eight triangles round a centre vertex (index 0) at height `apex` over a
// unit circle in z = 0; triangle k spans angles k and k + 1 (of 8).
TriangleMesh fan(double apex) {
  TriangleMesh m;
  m.positions.emplace_back(0, 0, apex);
  for (int k = 0; k < 8; ++k) {
    const double a = 2 * kPi * k / 8;
    m.positions.emplace_back(std::cos(a), std::sin(a), 0);
  }
  for (std::uint32_t k = 0; k < 8; ++k) m.triangles.push_back({0, 1 + k, 1 + (k + 1) % 8});
  return m;
}

Vec3 centroid(const TriangleMesh& m, std::uint32_t t) {
  const Tri& tri = m.triangles[t];
  return (m.positions[tri[0]] + m.positions[tri[1]] + m.positions[tri[2]]) / 3.0;
}

double brute_force_distance(const TriangleMesh& mesh, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Tri& t : mesh.triangles) {
    best = std::min(best, closest_point_on_triangle(p, mesh.positions[t[0]], mesh.positions[t[1]],
                                                    mesh.positions[t[2]])
                              .distance_squared);
  }
  return std::sqrt(best);
}

// Whether x lies in triangle t, to 1e-12 of its longest edge.
bool in_triangle(const TriangleMesh& m, const Tri& t, const Vec3& x) {
  const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
  const double size = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  return std::sqrt(closest_point_on_triangle(x, a, b, c).distance_squared) <= 1e-12 * size;
}

// Whether some triangle holds both ends and the midpoint of [a, b], found by
// looking at every triangle (the walk itself only asks the BVH).
bool in_one_triangle(const TriangleMesh& m, const Vec3& a, const Vec3& b) {
  for (const Tri& t : m.triangles) {
    if (in_triangle(m, t, a) && in_triangle(m, t, b) && in_triangle(m, t, 0.5 * (a + b))) {
      return true;
    }
  }
  return false;
}

// Every segment (the closing one too) in one triangle, and on the surface as
// measured, with no point repeated.
void expect_exactly_on_surface(const TriangleMesh& mesh, const TriangleBvh& bvh,
                               const ProjectedCurve& curve, bool closed) {
  const std::size_t n = curve.points.size();
  ASSERT_GE(n, 2u);
  for (std::size_t i = 0; i + (closed ? 0 : 1) < n; ++i) {
    const Vec3& a = curve.points[i];
    const Vec3& b = curve.points[(i + 1) % n];
    EXPECT_GT((b - a).norm(), 0.0) << "segment " << i;
    EXPECT_TRUE(in_one_triangle(mesh, a, b)) << "segment " << i << " of " << n;
    EXPECT_LE(segment_surface_distance(bvh, a, b, 1e-3), 1e-12) << "segment " << i;
  }
  EXPECT_LE(curve.max_surface_distance, 1e-12);
}

// The projected inputs (consecutive duplicates dropped) appear in the result
// in order, the first one first; an open curve ends with its last.
void expect_inputs_kept(const TriangleBvh& bvh, const std::vector<Vec3>& input,
                        const ProjectedCurve& curve, bool closed) {
  std::size_t at = 0;
  const Vec3 first = bvh.closest_point(input.front()).point;
  for (std::size_t i = 0; i < input.size(); ++i) {
    const Vec3 q = bvh.closest_point(input[i]).point;
    if (closed && i > 0 && q == first) continue;  // a closed curve's start is not repeated
    const auto it = std::find(curve.points.begin() + std::ptrdiff_t(at), curve.points.end(), q);
    ASSERT_NE(it, curve.points.end()) << "input " << q.transpose() << " missing or out of order";
    at = std::size_t(it - curve.points.begin());
  }
  EXPECT_EQ(curve.points.front(), first);
  if (!closed) {
    EXPECT_EQ(curve.points.back(), bvh.closest_point(input.back()).point);
  }
}

using test::expect_invalid;

TEST(SurfaceProjection, PointsOffASphereLandOnTheirClosestSurfacePoint) {
  const TriangleMesh mesh = icosphere(3, 1.0);
  const TriangleBvh bvh(mesh);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0), radius(0.5, 2.0);
  for (int k = 0; k < 50; ++k) {
    const Vec3 p = radius(rng) * Vec3(u(rng), u(rng), u(rng)).normalized();
    ProjectionOptions options;
    const ProjectedCurve curve = project_onto_surface(bvh, {p}, false, options);
    ASSERT_EQ(curve.points.size(), 1u);
    EXPECT_LT(bvh.closest_point(curve.points[0]).distance, 1e-12);
    EXPECT_NEAR((curve.points[0] - p).norm(), brute_force_distance(mesh, p), 1e-12);
  }
}

TEST(SurfaceProjection, CurvesOnASphereLieInOneTriangleASegment) {
  const TriangleMesh sphere = icosphere(3, 1.0);
  const TriangleBvh bvh(sphere);  // keeps a reference: the mesh must outlive it
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), radius(0.7, 1.4);
  for (bool closed : {false, true}) {
    for (int k = 0; k < 3; ++k) {
      // A ring off the sphere at a random tilt, six points: long chords
      // through the ball, their ends many triangles apart.
      const Vec3 axis = Vec3(u(rng), u(rng), u(rng)).normalized();
      const Vec3 e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
      std::vector<Vec3> ring;
      for (int j = 0; j < 6; ++j) {
        const double a = 2 * kPi * j / 6;
        ring.push_back(0.6 * axis + radius(rng) * (std::cos(a) * e1 + std::sin(a) * e2));
      }
      if (closed) ring.push_back(ring.front());  // a repeated start is not kept twice
      ProjectionOptions options;
      const ProjectedCurve curve = project_onto_surface(bvh, ring, closed, options);
      const std::string where = (closed ? "closed ring " : "open ring ") + std::to_string(k);
      SCOPED_TRACE(where);
      // Icosphere(3) edges are about 0.15 long, the chords about 1: many crossings.
      EXPECT_GT(curve.points.size(), 4 * ring.size());
      expect_exactly_on_surface(sphere, bvh, curve, closed);
      expect_inputs_kept(bvh, ring, curve, closed);
      if (closed) {
        EXPECT_NE(curve.points.back(), curve.points.front());
      }

      // The tolerance only measures unresolved segments: with none, it changes nothing.
      options.tolerance = 1e-9;
      const ProjectedCurve finer = project_onto_surface(bvh, ring, closed, options);
      EXPECT_EQ(finer.points, curve.points);
      EXPECT_EQ(finer.max_surface_distance, curve.max_surface_distance);
    }
  }
}

TEST(SurfaceProjection, QuarterTurnOnACylinderLiesInOneTriangleASegment) {
  const TriangleMesh tube = cylinder(1.0, 2.0, 64, 5);
  const TriangleBvh bvh(tube);
  const std::vector<Vec3> chord{Vec3(1.2, 0.05, 0.7), Vec3(-0.03, 1.3, 1.3)};
  const ProjectedCurve curve = project_onto_surface(bvh, chord, false, ProjectionOptions{});
  // It turns by 89 degrees, past at least 15 columns of 2 triangles each
  // (5.6 degrees wide): a point on each column edge and each diagonal.
  EXPECT_GE(curve.points.size(), 2u + 15u + 15u);
  expect_exactly_on_surface(tube, bvh, curve, false);
  expect_inputs_kept(bvh, chord, curve, false);
  // It goes round the tube, not through it.
  for (const Vec3& p : curve.points) {
    EXPECT_GT(std::hypot(p.x(), p.y()), std::cos(kPi / 64) - 1e-12);
  }
}

TEST(SurfaceProjection, SegmentOnAFlatFaceIsNotSplit) {
  const TriangleMesh box = test::make_cube(Vec3::Zero(), 2.0);
  const TriangleBvh bvh(box);
  // The top face is split along x + y = 2; both ends below it.
  const ProjectedCurve curve = project_onto_surface(bvh, {Vec3(0.1, 0.2, 2.5), Vec3(1.2, 0.5, 2.1)},
                                                    false, ProjectionOptions{});
  ASSERT_EQ(curve.points.size(), 2u);
  EXPECT_LT((curve.points[0] - Vec3(0.1, 0.2, 2.0)).norm(), 1e-12);
  EXPECT_LT((curve.points[1] - Vec3(1.2, 0.5, 2.0)).norm(), 1e-12);
  EXPECT_LT(curve.max_surface_distance, 1e-12);
}

TEST(SurfaceProjection, SegmentAcrossAFlatFaceGetsOnePointWhereItCrossesTheEdge) {
  const TriangleMesh box = test::make_cube(Vec3::Zero(), 2.0);
  const TriangleBvh bvh(box);
  const Vec3 a(0.1, 0.2, 2.0), b(1.9, 1.7, 2.0);
  const ProjectedCurve curve =
      project_onto_surface(bvh, {a + Vec3(0, 0, 0.5), b + Vec3(0, 0, 0.1)}, false, {});
  ASSERT_EQ(curve.points.size(), 3u);
  // Where the chord meets x + y = 2.
  const double t = (2.0 - (a.x() + a.y())) / ((b - a).x() + (b - a).y());
  EXPECT_LT((curve.points[1] - (a + t * (b - a))).norm(), 1e-12);
  EXPECT_LT(curve.max_surface_distance, 1e-12);
}

// The case that once left points clustered a few 1e-9 apart: a segment from
// a vertex into a triangle of its fan that is not beside the one the BVH
// names for the vertex. The vertex lies in both, so the segment stays whole.
TEST(SurfaceProjection, SegmentFromAVertexIntoAFarFanTriangleStaysWhole) {
  const TriangleMesh flat = fan(0.0);
  const TriangleBvh bvh(flat);
  const Vec3 centre = flat.positions[0];
  const std::uint32_t named = bvh.closest_point(centre).triangle;
  ASSERT_LT(named, 8u);
  for (std::uint32_t offset : {2u, 3u, 4u, 5u, 6u}) {  // sharing only the centre with `named`
    const Vec3 inside = centroid(flat, (named + offset) % 8);
    for (bool reversed : {false, true}) {
      const std::vector<Vec3> segment =
          reversed ? std::vector<Vec3>{inside, centre} : std::vector<Vec3>{centre, inside};
      const ProjectedCurve curve = project_onto_surface(bvh, segment, false, {});
      ASSERT_EQ(curve.points.size(), 2u) << "offset " << offset << (reversed ? " reversed" : "");
      EXPECT_EQ(curve.points.front(), bvh.closest_point(segment.front()).point);
      EXPECT_EQ(curve.points.back(), bvh.closest_point(segment.back()).point);
    }
  }
}

TEST(SurfaceProjection, HalvingLimitGoesThroughASharedVertexOrIsMeasured) {
  // On a tube, ends a quarter turn apart: their triangles share nothing.
  const TriangleMesh tube = cylinder(1.0, 2.0, 64, 5);
  const TriangleBvh tube_bvh(tube);
  const std::vector<Vec3> chord{Vec3(1.2, 0.05, 0.7), Vec3(-0.03, 1.3, 1.3)};
  ProjectionOptions options;
  options.tolerance = 1e-3;
  options.max_depth = 0;
  const ProjectedCurve straight = project_onto_surface(tube_bvh, chord, false, options);
  ASSERT_EQ(straight.points.size(), 2u);
  // The chord sags about 0.29 below the tube; the report says so.
  EXPECT_GT(straight.max_surface_distance, 0.25);
  EXPECT_EQ(straight.max_surface_distance,
            segment_surface_distance(tube_bvh, straight.points[0], straight.points[1],
                                     options.tolerance));
  // One halving: two segments, each still unresolved, each measured.
  options.max_depth = 1;
  const ProjectedCurve once = project_onto_surface(tube_bvh, chord, false, options);
  ASSERT_EQ(once.points.size(), 3u);
  EXPECT_GT(once.max_surface_distance, options.tolerance);
  EXPECT_LT(once.max_surface_distance, straight.max_surface_distance);

  // Over a raised fan, ends in triangles sharing only the apex: the walk
  // goes over the apex, on the surface, instead of under it.
  const TriangleMesh cone = fan(0.5);
  const TriangleBvh cone_bvh(cone);
  const Vec3 a = centroid(cone, 0), b = centroid(cone, 3);
  options.max_depth = 0;
  const ProjectedCurve over = project_onto_surface(cone_bvh, {a, b}, false, options);
  ASSERT_EQ(over.points.size(), 3u);
  EXPECT_EQ(over.points[1], cone.positions[0]);
  expect_exactly_on_surface(cone, cone_bvh, over, false);
}

TEST(SurfaceProjection, SegmentDistanceMatchesDenseSampling) {
  const TriangleMesh sphere = icosphere(3, 1.0);
  const TriangleBvh bvh(sphere);
  // Off a plane the answer is exact: the far end of a tilted segment.
  const TriangleMesh unit_cube = test::make_cube(Vec3::Zero(), 1.0);
  const TriangleBvh cube(unit_cube);
  EXPECT_NEAR(segment_surface_distance(cube, Vec3(0.3, 0.3, 1.0), Vec3(0.7, 0.5, 1.2), 1e-3), 0.2,
              1e-12);
  // On a sphere chord the estimate is at most the true maximum and, as the
  // sampling promises, short of it by less than a quarter tolerance.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    const Vec3 a = bvh.closest_point(Vec3(u(rng), u(rng), u(rng))).point;
    const Vec3 b = bvh.closest_point(a + 0.3 * Vec3(u(rng), u(rng), u(rng))).point;
    const double tolerance = 0.02;
    double dense = 0;
    for (int s = 0; s <= 2000; ++s) {
      dense = std::max(dense, bvh.closest_point(a + (s / 2000.0) * (b - a)).distance);
    }
    // Both are samplings of a 1-Lipschitz function, the dense one on a grid
    // (b - a) / 2000 apart.
    const double estimate = segment_surface_distance(bvh, a, b, tolerance);
    EXPECT_LE(estimate, dense + (b - a).norm() / 4000 + 1e-12);
    EXPECT_GT(estimate, dense - tolerance / 4);
  }
}

TEST(SurfaceProjection, RejectsInvalidInput) {
  const TriangleMesh sphere = icosphere(1, 1.0);
  const TriangleBvh bvh(sphere);
  const std::vector<Vec3> points{Vec3(2, 0, 0), Vec3(0, 2, 0)};
  for (double bad : {0.0, -1e-3, std::nan(""), std::numeric_limits<double>::infinity()}) {
    ProjectionOptions options;
    options.tolerance = bad;
    expect_invalid([&] { project_onto_surface(bvh, points, false, options); }, "tolerance");
    expect_invalid([&] { segment_surface_distance(bvh, points[0], points[1], bad); }, "tolerance");
  }
  expect_invalid([&] { project_onto_surface(bvh, {}, true, ProjectionOptions{}); }, "empty");
  std::vector<Vec3> broken = points;
  broken[1].z() = std::nan("");
  expect_invalid([&] { project_onto_surface(bvh, broken, false, ProjectionOptions{}); }, "point 1");
  expect_invalid([&] { segment_surface_distance(bvh, points[0], broken[1], 1e-3); }, "not finite");
  const TriangleMesh empty;
  const TriangleBvh nothing(empty);
  expect_invalid([&] { project_onto_surface(nothing, points, false, ProjectionOptions{}); },
                 "no triangles");
}

}  // namespace
}  // namespace shotpaint
