// Exact distances between points, segments and triangles, and the capsule
// (a swept sphere) that a stroke segment paints.
#pragma once

#include <algorithm>
#include <cmath>

#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

struct TrianglePoint {
  Vec3 point;        // closest point on the triangle
  Vec3 barycentric;  // its weights for (a, b, c)
  double distance_squared;
};

// Closest point of triangle (a, b, c) to p; degenerate triangles are handled.
TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Squared distance from p to segment [s0, s1]; *t receives the parameter of the closest point.
// Inline: the painting's inner loops call it millions of times per stroke.
inline double point_segment_distance_squared(const Vec3& p, const Vec3& s0, const Vec3& s1,
                                             double* t = nullptr) {
  const Vec3 d = s1 - s0;
  const double len2 = d.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((p - s0).dot(d) / len2, 0.0, 1.0) : 0.0;
  if (t) *t = u;
  return (p - (s0 + u * d)).squaredNorm();
}

// Squared distance between segments [p0, p1] and [q0, q1].
double segment_segment_distance_squared(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                                        const Vec3& q1);

// Squared distance between segment [s0, s1] and triangle (a, b, c); 0 when they cross.
double segment_triangle_distance_squared(const Vec3& s0, const Vec3& s1, const Vec3& a,
                                         const Vec3& b, const Vec3& c);

// The set of points within `radius` of segment [start, end] (a sphere when start == end).
struct Capsule {
  Vec3 start;
  Vec3 end;
  double radius;
  bool contains(const Vec3& p) const {
    return point_segment_distance_squared(p, start, end) < radius * radius;
  }
  // Exact; cheap tests (a corner inside, a bounding sphere outside) go first.
  bool meets_triangle(const Vec3& a, const Vec3& b, const Vec3& c) const;
  // Conservative and cheap: true whenever the triangle meets the capsule, and
  // also when only its bounding sphere (about its centroid) does. Traversals
  // use it: a few extra nodes visited cost less than exact tests on all.
  bool may_meet_triangle(const Vec3& a, const Vec3& b, const Vec3& c) const {
    const Vec3 g = (a + b + c) / 3.0;
    const double spread =
        std::sqrt(std::max({(a - g).squaredNorm(), (b - g).squaredNorm(), (c - g).squaredNorm()}));
    const double reach = radius + spread;
    return point_segment_distance_squared(g, start, end) <= reach * reach;
  }
  Box3 bounds() const {
    Box3 box;
    box.extend(start.cwiseMin(end) - Vec3::Constant(radius));
    box.extend(start.cwiseMax(end) + Vec3::Constant(radius));
    return box;
  }
};

}  // namespace shotpaint
