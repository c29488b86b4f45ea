// Plain triangle soup exchanged between readers, algorithms and writers:
// vertex positions and triangles as indices into them (libigl-style arrays).
#pragma once

#include <limits>
#include <vector>

#include "shotpaint/geometry/types.h"

namespace shotpaint {

struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
};

// Axis-aligned bounding box of a point set (empty set: min > max).
struct Box3 {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());
  void extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  double diagonal() const { return min.x() <= max.x() ? (max - min).norm() : 0.0; }
};

inline Box3 bounding_box(const TriangleMesh& mesh) {
  Box3 box;
  for (const Vec3& p : mesh.positions) box.extend(p);
  return box;
}

}  // namespace shotpaint
