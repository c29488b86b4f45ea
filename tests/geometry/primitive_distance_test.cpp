#include "shotpaint/geometry/primitive_distance.h"

#include <gtest/gtest.h>

#include <random>

namespace shotpaint {
namespace {

// Brute force: the minimum over a fine barycentric sampling.
double sampled_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  double best = 1e300;
  const int n = 200;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const Vec3 q = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
      best = std::min(best, (p - q).norm());
    }
  return best;
}

TEST(PrimitiveDistance, ClosestPointOnTriangleMatchesSampling) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 200; ++k) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vec3 p(u(rng), u(rng), u(rng));
    const TrianglePoint q = closest_point_on_triangle(p, a, b, c);
    const double d = std::sqrt(q.distance_squared);
    const double sampled = sampled_distance(p, a, b, c);
    EXPECT_LE(d, sampled + 1e-12);
    EXPECT_GT(d, sampled - 0.05);  // sampling resolution
    EXPECT_NEAR(q.barycentric.sum(), 1.0, 1e-12);
    EXPECT_LT((q.barycentric[0] * a + q.barycentric[1] * b + q.barycentric[2] * c - q.point).norm(),
              1e-12);
  }
}

TEST(PrimitiveDistance, SegmentThroughTriangleHasZeroDistance) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_EQ(segment_triangle_distance_squared(Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), a, b, c), 0.0);
  EXPECT_NEAR(segment_triangle_distance_squared(Vec3(2, 2, -1), Vec3(2, 2, 1), a, b, c), 4.5,
              1e-12);  // nearest: (0.5, 0.5, 0) on the hypotenuse
}

TEST(PrimitiveDistance, SegmentTriangleMatchesSampling) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 100; ++k) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vec3 s0(u(rng), u(rng), u(rng)), s1(u(rng), u(rng), u(rng));
    double sampled = 1e300;
    for (int i = 0; i <= 100; ++i) {
      const Vec3 p = s0 + (s1 - s0) * (i / 100.0);
      sampled =
          std::min(sampled, std::sqrt(closest_point_on_triangle(p, a, b, c).distance_squared));
    }
    const double d = std::sqrt(segment_triangle_distance_squared(s0, s1, a, b, c));
    EXPECT_LE(d, sampled + 1e-9);
    EXPECT_GT(d, sampled - 0.1);
  }
}

TEST(PrimitiveDistance, CapsuleContainsAndMeets) {
  const Capsule cap{Vec3(0, 0, 0), Vec3(2, 0, 0), 0.5};
  EXPECT_TRUE(cap.contains(Vec3(1, 0.4, 0)));
  EXPECT_FALSE(cap.contains(Vec3(1, 0.6, 0)));
  EXPECT_TRUE(cap.contains(Vec3(2.3, 0.3, 0)));
  EXPECT_TRUE(cap.meets_triangle(Vec3(1, 0.45, -1), Vec3(1, 0.45, 1), Vec3(1, 3, 0)));
  EXPECT_FALSE(cap.meets_triangle(Vec3(1, 0.55, -1), Vec3(1, 0.55, 1), Vec3(1, 3, 0)));
}

}  // namespace
}  // namespace shotpaint
