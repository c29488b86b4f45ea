#include "shotpaint/geometry/paint/triangle_bvh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <iostream>
#include <limits>
#include <random>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/primitive_distance.h"

namespace shotpaint {
namespace {

TEST(TriangleBvh, ClosestPointMatchesBruteForce) {
  const TriangleMesh mesh = test::sphere(3);
  const TriangleBvh bvh(mesh);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int k = 0; k < 300; ++k) {
    const Vec3 p(u(rng), u(rng), u(rng));
    double best = 1e300;
    for (const Tri& t : mesh.triangles) {
      best = std::min(best, closest_point_on_triangle(p, mesh.positions[t[0]], mesh.positions[t[1]],
                                                      mesh.positions[t[2]])
                                .distance_squared);
    }
    const SurfaceHit hit = bvh.closest_point(p);
    ASSERT_TRUE(hit.found());
    EXPECT_NEAR(hit.distance, std::sqrt(best), 1e-12);
    const Tri& t = mesh.triangles[hit.triangle];
    const Vec3 q = hit.barycentric[0] * mesh.positions[t[0]] +
                   hit.barycentric[1] * mesh.positions[t[1]] +
                   hit.barycentric[2] * mesh.positions[t[2]];
    EXPECT_LT((q - hit.point).norm(), 1e-12);
  }
}

// A mesh turned so that no face is aligned with the axes (axis-aligned boxes
// around its triangles are as fat as they get).
TriangleMesh turned(TriangleMesh mesh) {
  const Eigen::Matrix3d turn =
      (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(0.4, Vec3::UnitX()))
          .toRotationMatrix();
  for (Vec3& p : mesh.positions) p = turn * p;
  return mesh;
}

TEST(TriangleBvh, OrientedBoundsFindTheSameClosestPoints) {
  // A sphere, and two sheets 1e-3 apart facing each other: a node bound that
  // leaves out a triangle would show as a different distance.
  TriangleMesh sheets = test::flat_grid(24, 1.0);
  const auto base = static_cast<std::uint32_t>(sheets.positions.size());
  TriangleMesh upper = test::flat_grid(24, 1.0);
  for (Vec3& p : upper.positions) sheets.positions.push_back(p + Vec3(0.013, 0.0, 1e-3));
  for (const Tri& t : upper.triangles)
    sheets.triangles.push_back({t[0] + base, t[2] + base, t[1] + base});
  for (const TriangleMesh& mesh : {turned(test::sphere(4)), turned(sheets)}) {
    const TriangleBvh aligned(mesh);
    const TriangleBvh oriented(mesh, BvhOptions{true});
    ASSERT_TRUE(oriented.has_oriented_bounds());
    ASSERT_FALSE(aligned.has_oriented_bounds());
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.5, 1.5), offset(-0.05, 0.05);
    std::uniform_int_distribution<std::uint32_t> pick(0, std::uint32_t(mesh.triangles.size() - 1));
    for (int k = 0; k < 600; ++k) {
      Vec3 p(u(rng), u(rng), u(rng));
      if (k % 2 == 1) {  // near the surface, as a tool's centre is
        const Tri& t = mesh.triangles[pick(rng)];
        const Vec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
        p = (a + b + c) / 3.0 + offset(rng) * (b - a).cross(c - a).normalized();
      }
      const SurfaceHit x = aligned.closest_point(p);
      const SurfaceHit y = oriented.closest_point(p);
      ASSERT_TRUE(y.found());
      EXPECT_NEAR(y.distance, x.distance, 1e-14) << k;
      EXPECT_LT((y.point - x.point).norm(), 1e-9) << k;
    }
  }
}

// Triangles tested by a query from a point `height` above the middle of a
// turned flat grid of n x n squares.
std::size_t tested_above_grid(int n, double height, bool oriented) {
  const TriangleMesh grid = test::flat_grid(n, 1.0);
  const TriangleMesh mesh = turned(grid);
  const TriangleBvh bvh(mesh, BvhOptions{oriented});
  const Vec3 normal = (mesh.positions[1] - mesh.positions[0])
                          .cross(mesh.positions[std::size_t(n) + 1] - mesh.positions[0])
                          .normalized();
  const Vec3 centre = 0.5 * (mesh.positions.front() + mesh.positions.back());
  BvhQueryStats stats;
  const SurfaceHit hit =
      bvh.closest_point(centre + 0.013 * (mesh.positions[1] - mesh.positions[0]) + height * normal,
                        std::numeric_limits<double>::infinity(), &stats);
  EXPECT_NEAR(hit.distance, height, 1e-12);
  return stats.triangles_tested;
}

TEST(TriangleBvh, OrientedBoundsKeepAQueryAboveAFlatPatchLocal) {
  // A tool of radius 0.1 resting on the grid: with axis-aligned boxes alone
  // the query tests every triangle whose box pokes into its ball, a number
  // that grows with the density; turned boxes are flat there.
  const std::size_t aligned_coarse = tested_above_grid(32, 0.1, false);
  const std::size_t aligned_fine = tested_above_grid(128, 0.1, false);
  const std::size_t oriented_coarse = tested_above_grid(32, 0.1, true);
  const std::size_t oriented_fine = tested_above_grid(128, 0.1, true);
  std::cout << "triangles tested, 32x32 / 128x128 grid: aligned " << aligned_coarse << " / "
            << aligned_fine << ", oriented " << oriented_coarse << " / " << oriented_fine << "\n";
  EXPECT_GT(aligned_fine, 4 * aligned_coarse);
  EXPECT_LE(oriented_coarse, 24u);
  EXPECT_LE(oriented_fine, 24u);
  EXPECT_LT(4 * oriented_fine, aligned_fine);
}

TEST(TriangleBvh, MaxDistanceLimitsTheSearch) {
  const TriangleMesh mesh = test::sphere(2);
  const TriangleBvh bvh(mesh);
  EXPECT_FALSE(bvh.closest_point(Vec3(0, 0, 3), 1.0).found());
  EXPECT_TRUE(bvh.closest_point(Vec3(0, 0, 1.5), 1.0).found());
}

TEST(TriangleBvh, OverlapQueryFindsEveryTriangleWhoseBoxOverlaps) {
  const TriangleMesh mesh = test::sphere(3);
  const TriangleBvh bvh(mesh);
  Box3 query;
  query.extend(Vec3(0.2, -0.3, 0.1));
  query.extend(Vec3(0.9, 0.4, 0.8));
  std::vector<std::uint32_t> found;
  bvh.overlapping(query, found);
  std::sort(found.begin(), found.end());
  std::size_t expected = 0;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    Box3 b;
    for (std::uint32_t v : mesh.triangles[t]) b.extend(mesh.positions[v]);
    const bool overlaps =
        (b.min.array() <= query.max.array()).all() && (query.min.array() <= b.max.array()).all();
    if (overlaps) {
      ++expected;
      EXPECT_TRUE(std::binary_search(found.begin(), found.end(), t)) << t;
    }
  }
  EXPECT_EQ(found.size(), expected);
  EXPECT_GT(expected, 10u);
}

TEST(TriangleBvh, CapsuleQueryFindsWhatMeetsItExceptWhatLiesInsideTheOldOne) {
  const TriangleMesh mesh = test::sphere(4);
  const TriangleBvh bvh(mesh);
  const Capsule now{Vec3(0.3, 0.2, 0.9), Vec3(0.45, 0.25, 0.85), 0.5};
  const Capsule before{Vec3(0.25, 0.2, 0.92), Vec3(0.3, 0.2, 0.9), 0.5};
  std::vector<std::uint32_t> all, fresh;
  bvh.meeting(now, all);
  bvh.meeting(now, fresh, &before);
  std::sort(all.begin(), all.end());
  std::sort(fresh.begin(), fresh.end());
  std::size_t meets = 0, inside = 0;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3& a = mesh.positions[mesh.triangles[t][0]];
    const Vec3& b = mesh.positions[mesh.triangles[t][1]];
    const Vec3& c = mesh.positions[mesh.triangles[t][2]];
    const bool listed = std::binary_search(all.begin(), all.end(), t);
    // Every triangle that truly meets the capsule is listed; listed ones at
    // least pass the conservative test.
    if (now.meets_triangle(a, b, c)) {
      ++meets;
      EXPECT_TRUE(listed) << t;
    }
    if (listed) {
      EXPECT_TRUE(now.may_meet_triangle(a, b, c)) << t;
    }
    const bool in = before.contains(a) && before.contains(b) && before.contains(c);
    inside += listed && in;
    EXPECT_EQ(std::binary_search(fresh.begin(), fresh.end(), t), listed && !in) << t;
  }
  EXPECT_GT(meets, 100u);
  EXPECT_LT(all.size(), mesh.triangles.size() / 2);
  EXPECT_GT(inside, 50u);
  EXPECT_GT(fresh.size(), 10u);
}

}  // namespace
}  // namespace shotpaint
