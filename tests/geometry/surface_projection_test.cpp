#include "shotpaint/geometry/surface_projection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <string>

#include "expect_error.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/primitive_distance.h"
#include "test_meshes.h"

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

double brute_force_distance(const TriangleMesh& mesh, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Tri& t : mesh.triangles) {
    best = std::min(best, closest_point_on_triangle(p, mesh.positions[t[0]], mesh.positions[t[1]],
                                                    mesh.positions[t[2]])
                              .distance_squared);
  }
  return std::sqrt(best);
}

// Every point on the surface, every segment (the closing one too) within tolerance.
void expect_on_surface(const TriangleBvh& bvh, const ProjectedCurve& curve, bool closed,
                       double tolerance) {
  const std::size_t n = curve.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_LT(bvh.closest_point(curve.points[i]).distance, 1e-9) << "point " << i;
  }
  for (std::size_t i = 0; i + (closed ? 0 : 1) < n; ++i) {
    EXPECT_LE(segment_surface_distance(bvh, curve.points[i], curve.points[(i + 1) % n], tolerance),
              tolerance)
        << "segment " << i;
  }
  EXPECT_LE(curve.max_surface_distance, tolerance);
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
    EXPECT_LT(bvh.closest_point(curve.points[0]).distance, 1e-9);
    EXPECT_NEAR((curve.points[0] - p).norm(), brute_force_distance(mesh, p), 1e-12);
  }
}

TEST(SurfaceProjection, DensifiedCurvesStayWithinToleranceOnASphere) {
  const TriangleMesh sphere = icosphere(4, 1.0);
  const TriangleBvh bvh(sphere);  // keeps a reference: the mesh must outlive it
  for (bool closed : {false, true}) {
    // Six points well off the sphere: a ring at 30 degrees latitude.
    std::vector<Vec3> ring;
    for (int k = 0; k < 6; ++k) {
      const double a = 2 * kPi * k / 6;
      ring.emplace_back(1.3 * std::cos(a), 1.3 * std::sin(a), 0.75);
    }
    std::size_t coarser_count = 0;
    for (double tolerance : {5e-2, 1e-2, 1e-3}) {
      ProjectionOptions options;
      options.tolerance = tolerance;
      const ProjectedCurve curve = project_onto_surface(bvh, ring, closed, options);
      EXPECT_GT(curve.points.size(), std::max(ring.size(), coarser_count));
      coarser_count = curve.points.size();
      expect_on_surface(bvh, curve, closed, tolerance);
      if (closed) {
        EXPECT_GT((curve.points.back() - curve.points.front()).norm(), 0.0);
      }
      // A chord of the unit sphere sags by about L^2 / 8 in the middle, so
      // no segment much longer than sqrt(8 tolerance) survives.
      const double longest_allowed = 2.0 * std::sqrt(8.0 * tolerance);
      for (std::size_t i = 0; i + 1 < curve.points.size(); ++i) {
        EXPECT_LT((curve.points[i + 1] - curve.points[i]).norm(), longest_allowed);
      }
    }
  }
}

TEST(SurfaceProjection, ChordAcrossACylinderIsDensified) {
  const TriangleMesh tube = cylinder(1.0, 2.0, 128, 4);
  const TriangleBvh bvh(tube);
  const std::vector<Vec3> chord{Vec3(1.2, 0, 1), Vec3(0, 1.2, 1)};  // a quarter turn
  ProjectionOptions options;
  options.tolerance = 1e-3;
  const ProjectedCurve curve = project_onto_surface(bvh, chord, false, options);
  EXPECT_GT(curve.points.size(), 2u);
  EXPECT_LT((curve.points.front() - Vec3(1, 0, 1)).norm(), 1e-9);
  EXPECT_LT((curve.points.back() - Vec3(0, 1, 1)).norm(), 1e-9);
  expect_on_surface(bvh, curve, false, options.tolerance);

  // With one split allowed the sag cannot be removed, and the report says so.
  options.max_depth = 1;
  const ProjectedCurve coarse = project_onto_surface(bvh, chord, false, options);
  EXPECT_EQ(coarse.points.size(), 3u);
  EXPECT_GT(coarse.max_surface_distance, options.tolerance);
}

TEST(SurfaceProjection, SegmentOnAFlatFaceIsNotSplit) {
  const TriangleMesh box = test::make_cube(Vec3::Zero(), 2.0);
  const TriangleBvh bvh(box);
  ProjectionOptions options;
  options.tolerance = 1e-4;
  const ProjectedCurve curve =
      project_onto_surface(bvh, {Vec3(0.1, 0.2, 2.5), Vec3(1.9, 1.7, 2.1)}, false, options);
  ASSERT_EQ(curve.points.size(), 2u);
  EXPECT_LT((curve.points[0] - Vec3(0.1, 0.2, 2.0)).norm(), 1e-12);
  EXPECT_LT((curve.points[1] - Vec3(1.9, 1.7, 2.0)).norm(), 1e-12);
  EXPECT_LT(curve.max_surface_distance, 1e-12);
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
