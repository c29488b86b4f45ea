// What the proxy renderer's tests share: options without friction, a press
// from free space into contact, and closed meshes with an independent
// inside test.
#pragma once

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/primitive_distance.h"
#include "shotpaint/haptics/proxy_renderer.h"

namespace shotpaint::haptics::proxy_test {

using shotpaint::test::box;

constexpr double kK = 100.0;  // N per model unit

inline ProxyOptions frictionless(double radius = 0.0, bool shading = false) {
  ProxyOptions o;
  o.tool_radius = radius;
  o.stiffness = kK;
  o.static_friction_n = 0.0;
  o.kinetic_friction = 0.0;
  o.damping = 0.0;
  o.shading = shading;
  return o;
}

inline double angle_deg(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

// Steps from `outside` (free) to `inside` and returns the second result.
inline ProxyResult press(ProxyRenderer& r, const Vec3& outside, const Vec3& inside) {
  const ProxyResult free = r.step(outside, Vec3::Zero(), 1e-3);
  EXPECT_FALSE(free.contact);
  return r.step(inside, Vec3::Zero(), 1e-3);
}

inline double distance_to(const TriangleMesh& m, const Vec3& p) {
  double best = INFINITY;
  for (const Tri& t : m.triangles) {
    best = std::min(
        best, closest_point_on_triangle(p, m.positions[t[0]], m.positions[t[1]], m.positions[t[2]])
                  .distance_squared);
  }
  return std::sqrt(best);
}

// Ray parity (independent of the renderer's pseudo-normal test): inside a
// closed mesh when a ray crosses it an odd number of times.
inline bool inside_closed(const TriangleMesh& m, const Vec3& p) {
  const Vec3 d = Vec3(0.5377, 0.7183, 0.4412).normalized();
  int crossings = 0;
  for (const Tri& t : m.triangles) {
    const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
    const Vec3 e1 = b - a, e2 = c - a, h = d.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-15) continue;
    const Vec3 s = p - a;
    const double u = s.dot(h) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Vec3 q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    if (e2.dot(q) / det > 0.0) ++crossings;
  }
  return crossings % 2 == 1;
}

// Closed torus around z (major radius 1), outward oriented.
inline TriangleMesh torus(double minor, int around, int section) {
  TriangleMesh m;
  for (int i = 0; i < around; ++i) {
    for (int j = 0; j < section; ++j) {
      const double u = 2.0 * M_PI * i / around, v = 2.0 * M_PI * j / section;
      const double ring = 1.0 + minor * std::cos(v);
      m.positions.emplace_back(ring * std::cos(u), ring * std::sin(u), minor * std::sin(v));
    }
  }
  auto id = [&](int i, int j) {
    return static_cast<std::uint32_t>((i % around) * section + (j % section));
  };
  for (int i = 0; i < around; ++i) {
    for (int j = 0; j < section; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

// The inside of a box: the box with every triangle flipped (a closed room).
inline TriangleMesh room(const Vec3& lo, const Vec3& hi) {
  TriangleMesh m = box(lo, hi);
  for (Tri& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

}  // namespace shotpaint::haptics::proxy_test
