#include "shotpaint/geometry/triangle_bvh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "paint_test_meshes.h"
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
                                                      mesh.positions[t[2]]).distance_squared);
    }
    const SurfaceHit hit = bvh.closest_point(p);
    ASSERT_TRUE(hit.found());
    EXPECT_NEAR(hit.distance, std::sqrt(best), 1e-12);
    const Tri& t = mesh.triangles[hit.triangle];
    const Vec3 q = hit.barycentric[0] * mesh.positions[t[0]] + hit.barycentric[1] * mesh.positions[t[1]] +
                   hit.barycentric[2] * mesh.positions[t[2]];
    EXPECT_LT((q - hit.point).norm(), 1e-12);
  }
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
    const bool overlaps = (b.min.array() <= query.max.array()).all() &&
                          (query.min.array() <= b.max.array()).all();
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
