#include "shotpaint/geometry/boundary/catmull_rom.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "geometry/expect_error.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/primitive_distance.h"

namespace shotpaint {
namespace {

constexpr double kPi = std::numbers::pi;

double cross_z(const Vec3& u, const Vec3& v) { return u.x() * v.y() - u.y() * v.x(); }

// Proper crossing of segments [a, b] and [c, d] in the xy plane.
bool segments_cross_xy(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double d1 = cross_z(b - a, c - a), d2 = cross_z(b - a, d - a);
  const double d3 = cross_z(d - c, a - c), d4 = cross_z(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

// Whether two non-adjacent segments of a planar polyline cross.
bool self_intersects_xy(const std::vector<Vec3>& p, bool closed) {
  const std::size_t n = p.size(), segments = closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    for (std::size_t j = i + 2; j < segments; ++j) {
      if (closed && i == 0 && j == segments - 1) continue;  // adjacent through the seam
      if (segments_cross_xy(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) return true;
    }
  }
  return false;
}

// Signed turning angles (about +z) between consecutive segments.
std::vector<double> turning_angles(const std::vector<Vec3>& p, bool closed) {
  const std::size_t n = p.size();
  std::vector<double> turns;
  const std::size_t first = closed ? 0 : 1, last = closed ? n : n - 1;
  for (std::size_t i = first; i < last; ++i) {
    const Vec3 in = p[i] - p[(i + n - 1) % n], out = p[(i + 1) % n] - p[i];
    turns.push_back(std::atan2(cross_z(in, out), in.head<2>().dot(out.head<2>())));
  }
  return turns;
}

// Arc-length position of p on the polyline (the nearest segment's).
double arc_position(const std::vector<Vec3>& poly, bool closed, const Vec3& p) {
  const std::size_t n = poly.size(), segments = closed ? n : n - 1;
  double best = std::numeric_limits<double>::infinity(), at = 0, walked = 0;
  for (std::size_t i = 0; i < segments; ++i) {
    const Vec3 &a = poly[i], &b = poly[(i + 1) % n];
    double t = 0;
    const double d2 = point_segment_distance_squared(p, a, b, &t);
    if (d2 < best) {
      best = d2;
      at = walked + t * (b - a).norm();
    }
    walked += (b - a).norm();
  }
  EXPECT_LT(std::sqrt(best), 1e-9) << "key point is not on the polyline";
  return at;
}

double polyline_length(const std::vector<Vec3>& poly, bool closed) {
  double length = 0;
  for (std::size_t i = 0; i + 1 < poly.size(); ++i) length += (poly[i + 1] - poly[i]).norm();
  if (closed) length += (poly.front() - poly.back()).norm();
  return length;
}

// Points of a radius-r circle about the z axis at random, uneven angular gaps
// between min_gap and max_gap (radians), normalised to go once around.
std::vector<Vec3> uneven_circle(double r, double min_gap, double max_gap, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> gap(min_gap, max_gap);
  std::vector<double> gaps;
  double total = 0;
  while (total < 2 * kPi) {
    gaps.push_back(gap(rng));
    total += gaps.back();
  }
  std::vector<Vec3> points;
  double angle = 0;
  for (double g : gaps) {
    points.emplace_back(r * std::cos(angle), r * std::sin(angle), 0.0);
    angle += g * 2 * kPi / total;
  }
  return points;
}

std::vector<Vec3> random_keys(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> keys{Vec3::Zero()};
  while (keys.size() < n) {
    const Vec3 step(u(rng), u(rng), u(rng));
    keys.push_back(keys.back() + (0.5 + 0.5 * std::abs(u(rng))) * step.normalized());
  }
  return keys;
}

using test::expect_invalid;

TEST(CatmullRom, PassesThroughEveryKeyAndIsContinuous) {
  const std::vector<Vec3> keys = random_keys(9, 3);
  for (CatmullRomKind kind : {CatmullRomKind::kUniform, CatmullRomKind::kCentripetal}) {
    for (bool closed : {false, true}) {
      SmoothingOptions options;
      options.kind = kind;
      options.samples_per_segment = 200;
      const std::vector<Vec3> curve = catmull_rom(keys, closed, options);
      const std::size_t segments = closed ? keys.size() : keys.size() - 1;
      ASSERT_EQ(curve.size(), segments * 200 + (closed ? 0 : 1));
      for (std::size_t i = 0; i < keys.size(); ++i) {
        EXPECT_LT((curve[i * 200] - keys[i]).norm(), 1e-12) << "key " << i;
      }
      // No jump anywhere, in particular not next to a key: with 200 samples
      // per chord of length <= 1, steps stay far below a chord.
      const std::size_t steps = closed ? curve.size() : curve.size() - 1;
      for (std::size_t i = 0; i < steps; ++i) {
        EXPECT_LT((curve[(i + 1) % curve.size()] - curve[i]).norm(), 0.05) << "sample " << i;
      }
      if (closed) {
        EXPECT_GT((curve.back() - curve.front()).norm(), 1e-6);
      }
    }
  }
}

TEST(CatmullRom, TwoOpenKeysGiveTheStraightSegment) {
  const std::vector<Vec3> keys{Vec3(1, 2, 3), Vec3(4, -2, 3)};
  for (CatmullRomKind kind : {CatmullRomKind::kUniform, CatmullRomKind::kCentripetal}) {
    SmoothingOptions options;
    options.kind = kind;
    options.samples_per_segment = 10;
    const std::vector<Vec3> curve = catmull_rom(keys, false, options);
    ASSERT_EQ(curve.size(), 11u);
    for (std::size_t j = 0; j <= 10; ++j) {
      // Mirrored phantom ends make both tangents the chord: uniform speed.
      const Vec3 expected = keys[0] + (static_cast<double>(j) / 10.0) * (keys[1] - keys[0]);
      EXPECT_LT((curve[j] - expected).norm(), 1e-12) << "sample " << j;
    }
  }
}

TEST(CatmullRom, CentripetalFollowsAnUnevenlySampledCircle) {
  const double r = 10.0;
  // Neighbouring gaps differ up to 7.5 times.
  const std::vector<Vec3> keys = uneven_circle(r, 2.0 * kPi / 180, 15.0 * kPi / 180, 11);
  SmoothingOptions options;
  options.samples_per_segment = 32;
  const std::vector<Vec3> curve = catmull_rom(keys, true, options);
  double worst = 0;
  for (const Vec3& p : curve) worst = std::max(worst, std::abs(p.norm() - r));
  EXPECT_LT(worst, 0.01 * r);
  EXPECT_FALSE(self_intersects_xy(curve, true));
  // Winds around exactly once, with no sharp backward kink anywhere (Catmull-
  // Rom does not preserve convexity, so tiny backward turns are allowed).
  double total = 0;
  for (double t : turning_angles(curve, true)) {
    EXPECT_GT(t, -0.01);
    total += t;
  }
  EXPECT_NEAR(total, 2 * kPi, 1e-9);
}

// The centripetal curve as a Hermite segment with the non-uniform Catmull-Rom
// tangents, written independently of the pyramid form the library uses.
Vec3 centripetal_by_tangents(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3,
                             double s) {
  const double d0 = std::sqrt((p1 - p0).norm()), d1 = std::sqrt((p2 - p1).norm()),
               d2 = std::sqrt((p3 - p2).norm());
  const Vec3 m1 = d1 * ((p1 - p0) / d0 - (p2 - p0) / (d0 + d1) + (p2 - p1) / d1);
  const Vec3 m2 = d1 * ((p2 - p1) / d1 - (p3 - p1) / (d1 + d2) + (p3 - p2) / d2);
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p1 + (s3 - 2 * s2 + s) * m1 + (-2 * s3 + 3 * s2) * p2 +
         (s3 - s2) * m2;
}

TEST(CatmullRom, CentripetalMatchesTheTangentForm) {
  const std::vector<Vec3> keys = random_keys(7, 21);
  SmoothingOptions options;
  options.samples_per_segment = 10;
  const std::vector<Vec3> curve = catmull_rom(keys, true, options);
  const std::size_t n = keys.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < 10; ++j) {
      const Vec3 expected = centripetal_by_tangents(keys[(i + n - 1) % n], keys[i],
                                                    keys[(i + 1) % n], keys[(i + 2) % n], j / 10.0);
      EXPECT_LT((curve[i * 10 + j] - expected).norm(), 1e-12) << "segment " << i << " sample " << j;
    }
  }
}

TEST(CatmullRom, UniformLoopsOnUnevenKeysWhereCentripetalDoesNot) {
  // Two close keys between two far ones (the classic failure of the uniform
  // parameterisation): the long tangents overshoot the short chord.
  const std::vector<Vec3> keys{Vec3(-10, -1, 0), Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(10.1, -1, 0)};
  SmoothingOptions options;
  options.samples_per_segment = 400;
  options.kind = CatmullRomKind::kUniform;
  const std::vector<Vec3> uniform = catmull_rom(keys, false, options);
  options.kind = CatmullRomKind::kCentripetal;
  const std::vector<Vec3> centripetal = catmull_rom(keys, false, options);
  EXPECT_TRUE(self_intersects_xy(uniform, false));
  EXPECT_FALSE(self_intersects_xy(centripetal, false));
  // The short segment: the uniform one runs back past its start key, the
  // centripetal one keeps moving forward along the chord.
  double uniform_min_x = 0, centripetal_min_step = std::numeric_limits<double>::infinity();
  for (std::size_t i = 400; i < 800; ++i) {
    uniform_min_x = std::min(uniform_min_x, uniform[i].x());
    centripetal_min_step =
        std::min(centripetal_min_step, centripetal[i + 1].x() - centripetal[i].x());
  }
  EXPECT_LT(uniform_min_x, -0.1);
  EXPECT_GT(centripetal_min_step, 0.0);
}

TEST(CatmullRom, TurningAngleIsBoundedOnACircle) {
  std::vector<Vec3> circle;
  for (int k = 0; k < 720; ++k) {
    const double a = 2 * kPi * k / 720;
    circle.emplace_back(5 * std::cos(a), 5 * std::sin(a), 0.0);
  }
  for (CatmullRomKind kind : {CatmullRomKind::kUniform, CatmullRomKind::kCentripetal}) {
    SmoothingOptions options;
    options.kind = kind;
    options.spacing = 2 * kPi * 5 / 24;  // about 24 keys
    options.samples_per_segment = 8;
    const std::vector<Vec3> curve = smooth_polyline(circle, true, options);
    const double even_turn = 2 * kPi / static_cast<double>(curve.size());
    for (double t : turning_angles(curve, true)) {
      EXPECT_GT(t, 0.5 * even_turn);
      EXPECT_LT(t, 1.5 * even_turn);
    }
  }
}

TEST(CatmullRom, CoincidentKeysAreMergedFirst) {
  std::vector<Vec3> keys = random_keys(5, 7);
  std::vector<Vec3> doubled;
  for (const Vec3& k : keys) doubled.insert(doubled.end(), {k, k});
  SmoothingOptions options;
  options.samples_per_segment = 4;
  for (bool closed : {false, true}) {
    const std::vector<Vec3> a = catmull_rom(keys, closed, options);
    const std::vector<Vec3> b = catmull_rom(doubled, closed, options);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_TRUE(b[i].allFinite());
      EXPECT_LT((a[i] - b[i]).norm(), 1e-12);
    }
  }
  const std::vector<Vec3> same(4, Vec3(1, 1, 1));
  EXPECT_EQ(catmull_rom(same, true, options).size(), 1u);
}

TEST(CatmullRomKeyPoints, KeepEndsAndSpaceEvenlyByArcLength) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> poly{Vec3::Zero()};
  for (int i = 0; i < 300; ++i) poly.push_back(poly.back() + Vec3(u(rng), u(rng), u(rng)) * 0.5);
  const double length = polyline_length(poly, false), spacing = 1.0;
  ASSERT_GT(length / spacing, 50.0);  // so rounding the count moves spacing by < 1%
  const std::vector<Vec3> keys = key_points(poly, false, spacing);
  EXPECT_EQ(keys.front(), poly.front());
  EXPECT_EQ(keys.back(), poly.back());
  const double step = length / static_cast<double>(keys.size() - 1);
  EXPECT_NEAR(step, spacing, 0.01 * spacing);
  double previous = 0;
  for (std::size_t i = 1; i < keys.size(); ++i) {
    const double at = i + 1 == keys.size() ? length : arc_position(poly, false, keys[i]);
    EXPECT_NEAR(at - previous, step, 1e-9 * length) << "interval " << i;
    previous = at;
  }
}

TEST(CatmullRomKeyPoints, ClosedLoopIsEvenAndDoesNotRepeatTheStart) {
  std::vector<Vec3> poly;  // square 4 x 4 with uneven vertex spacing
  for (double x : {0.0, 0.3, 2.5, 4.0}) poly.emplace_back(x, 0, 0);
  for (double y : {1.0, 4.0}) poly.emplace_back(4, y, 0);
  for (double x : {3.0, 0.0}) poly.emplace_back(x, 4, 0);
  poly.emplace_back(0, 2.2, 0);
  const std::vector<Vec3> keys = key_points(poly, true, 0.7);
  const double length = polyline_length(poly, true);
  ASSERT_EQ(keys.size(), static_cast<std::size_t>(std::llround(length / 0.7)));
  EXPECT_EQ(keys.front(), poly.front());
  const double step = length / static_cast<double>(keys.size());
  for (std::size_t i = 1; i < keys.size(); ++i) {
    EXPECT_NEAR(arc_position(poly, true, keys[i]), i * step, 1e-9) << "key " << i;
  }
  // The gap back to the start is a full step, not a repeat of the first point.
  EXPECT_NEAR(length - arc_position(poly, true, keys.back()), step, 1e-9);
}

TEST(CatmullRomKeyPoints, ShortPolylinesKeepEndsOrThreePoints) {
  const std::vector<Vec3> open{Vec3(0, 0, 0), Vec3(0.2, 0.1, 0), Vec3(0.3, 0, 0)};
  const std::vector<Vec3> open_keys = key_points(open, false, 5.0);
  ASSERT_EQ(open_keys.size(), 2u);
  EXPECT_EQ(open_keys[0], open.front());
  EXPECT_EQ(open_keys[1], open.back());

  const std::vector<Vec3> loop{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  const std::vector<Vec3> loop_keys = key_points(loop, true, 100.0);
  ASSERT_EQ(loop_keys.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(arc_position(loop, true, loop_keys[i]), i * 4.0 / 3.0, 1e-12);
  }
}

TEST(CatmullRom, RejectsInvalidInput) {
  const std::vector<Vec3> poly{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 1, 0)};
  for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    expect_invalid([&] { key_points(poly, false, bad); }, "spacing");
    SmoothingOptions options;
    options.spacing = bad;
    expect_invalid([&] { smooth_polyline(poly, true, options); }, "spacing");
  }
  expect_invalid([&] { key_points({}, false, 1.0); }, "empty");
  expect_invalid([&] { catmull_rom({}, false, SmoothingOptions{}); }, "empty");
  std::vector<Vec3> broken = poly;
  broken[1].y() = std::nan("");
  expect_invalid([&] { key_points(broken, false, 1.0); }, "point 1");
  broken[1].y() = std::numeric_limits<double>::infinity();
  expect_invalid([&] { catmull_rom(broken, true, SmoothingOptions{}); }, "point 1");
  SmoothingOptions zero_samples;
  zero_samples.samples_per_segment = 0;
  expect_invalid([&] { catmull_rom(poly, false, zero_samples); }, "samples_per_segment");
}

}  // namespace
}  // namespace shotpaint
