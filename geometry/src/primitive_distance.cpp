#include "shotpaint/geometry/primitive_distance.h"

#include <algorithm>
#include <cmath>

namespace shotpaint {

TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                        const Vec3& c) {
  // Voronoi-region walk over the triangle's vertices, edges and face.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  auto make = [&](double u, double v, double w) {
    const Vec3 q = u * a + v * b + w * c;
    return TrianglePoint{q, Vec3(u, v, w), (p - q).squaredNorm()};
  };
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return make(1, 0, 0);
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return make(0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 && d1 - d3 > 0.0) {
    const double v = d1 / (d1 - d3);
    return make(1 - v, v, 0);
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return make(0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 && d2 - d6 > 0.0) {
    const double w = d2 / (d2 - d6);
    return make(1 - w, 0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 && (d4 - d3) + (d5 - d6) > 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return make(0, 1 - w, w);
  }
  const double sum = va + vb + vc;
  if (sum > 0.0) {
    const double v = vb / sum, w = vc / sum;
    return make(1 - v - w, v, w);
  }
  // Degenerate triangle: the closest of its three edges.
  double t = 0;
  TrianglePoint best = make(1, 0, 0);
  const Vec3* corners[3] = {&a, &b, &c};
  for (int e = 0; e < 3; ++e) {
    const Vec3& s0 = *corners[e];
    const Vec3& s1 = *corners[(e + 1) % 3];
    const double d = point_segment_distance_squared(p, s0, s1, &t);
    if (d < best.distance_squared) {
      Vec3 bary = Vec3::Zero();
      bary[e] = 1 - t;
      bary[(e + 1) % 3] = t;
      best = TrianglePoint{s0 + t * (s1 - s0), bary, d};
    }
  }
  return best;
}

double segment_segment_distance_squared(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                                        const Vec3& q1) {
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a == 0.0 && e == 0.0) return r.squaredNorm();
  if (a == 0.0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e == 0.0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + s * d1) - (q0 + t * d2)).squaredNorm();
}

double segment_triangle_distance_squared(const Vec3& s0, const Vec3& s1, const Vec3& a,
                                         const Vec3& b, const Vec3& c) {
  // Crossing test against the triangle's plane first.
  const Vec3 n = (b - a).cross(c - a);
  const double h0 = n.dot(s0 - a), h1 = n.dot(s1 - a);
  if ((h0 <= 0.0 && h1 >= 0.0) || (h0 >= 0.0 && h1 <= 0.0)) {
    if (h0 != h1) {
      const Vec3 x = s0 + (h0 / (h0 - h1)) * (s1 - s0);
      const double e0 = (b - a).cross(x - a).dot(n);
      const double e1 = (c - b).cross(x - b).dot(n);
      const double e2 = (a - c).cross(x - c).dot(n);
      if ((e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0)) return 0.0;
    }
  }
  double best = closest_point_on_triangle(s0, a, b, c).distance_squared;
  best = std::min(best, closest_point_on_triangle(s1, a, b, c).distance_squared);
  best = std::min(best, segment_segment_distance_squared(s0, s1, a, b));
  best = std::min(best, segment_segment_distance_squared(s0, s1, b, c));
  best = std::min(best, segment_segment_distance_squared(s0, s1, c, a));
  return best;
}

bool Capsule::meets_triangle(const Vec3& a, const Vec3& b, const Vec3& c) const {
  if (contains(a) || contains(b) || contains(c)) return true;
  if (!may_meet_triangle(a, b, c)) return false;
  return segment_triangle_distance_squared(start, end, a, b, c) <= radius * radius;
}

}  // namespace shotpaint
