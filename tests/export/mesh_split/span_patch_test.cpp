#include "span_patch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <utility>

namespace shotpaint {
namespace {

std::vector<Vec3> circle(double r, int n, double wave = 0.0) {
  std::vector<Vec3> loop;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    loop.emplace_back(r * std::cos(a), r * std::sin(a), wave * std::sin(2.0 * a));
  }
  return loop;
}

Vec3 point_of(const SpanPatch& s, const std::vector<Vec3>& loop, std::uint32_t k) {
  return k < loop.size() ? loop[k] : s.inner[k - loop.size()];
}

TEST(SpanPatch, AFlatCircleIsSpannedByItsDiscWithInnerVertices) {
  const std::vector<Vec3> loop = circle(10.0, 64);
  const std::optional<SpanPatch> span = span_loop(loop);
  ASSERT_TRUE(span.has_value());
  EXPECT_GT(span->inner.size(), 20u);  // refined: not a fan of slivers across the loop
  double area = 0.0;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : span->triangles) {
    const Vec3 a = point_of(*span, loop, t[0]), b = point_of(*span, loop, t[1]),
               c = point_of(*span, loop, t[2]);
    area += 0.5 * (b - a).cross(c - a).norm();
    for (int j = 0; j < 3; ++j) ++edges[{t[j], t[(j + 1) % 3]}];
  }
  // The regular 64-gon's area, within the rounding of its edges.
  EXPECT_NEAR(area, 0.5 * 64 * 100.0 * std::sin(2.0 * std::numbers::pi / 64), 1e-6 * area);
  for (const Vec3& p : span->inner) EXPECT_NEAR(p.z(), 0.0, 1e-9);
  // Oriented consistently, bounded by the loop's edges only: every inner
  // edge is met once each way, every loop edge once.
  for (const auto& [e, n] : edges) {
    EXPECT_EQ(n, 1);
    const bool on_loop = e.first < loop.size() && e.second < loop.size() &&
                         ((e.first + 1) % loop.size() == e.second ||
                          (e.second + 1) % loop.size() == e.first);
    EXPECT_EQ(edges.count({e.second, e.first}), on_loop ? 0u : 1u);
  }
}

TEST(SpanPatch, ASaddleLoopGetsASmoothMembraneInsideItsHeights) {
  // A circle rising and falling twice (a saddle's rim): the faired membrane
  // stays between the rim's heights and passes the middle near z = 0.
  const std::vector<Vec3> loop = circle(10.0, 96, 2.0);
  const std::optional<SpanPatch> span = span_loop(loop);
  ASSERT_TRUE(span.has_value());
  double nearest = 1e9, height = 0.0;
  for (const Vec3& p : span->inner) {
    EXPECT_LE(std::abs(p.z()), 2.0 + 1e-9);
    const double r = std::hypot(p.x(), p.y());
    if (r < nearest) nearest = r, height = p.z();
  }
  EXPECT_LT(nearest, 2.0);
  EXPECT_LT(std::abs(height), 0.3);
}

TEST(SpanPatch, TooFewPointsSpanNothing) {
  EXPECT_FALSE(span_loop({Vec3(0, 0, 0), Vec3(1, 0, 0)}).has_value());
}

}  // namespace
}  // namespace shotpaint
