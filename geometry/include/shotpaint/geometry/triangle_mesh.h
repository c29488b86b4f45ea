// Plain triangle soup exchanged between readers, algorithms and writers:
// vertex positions and triangles as indices into them (libigl-style arrays).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace shotpaint {

using Vec3 = Eigen::Vector3d;
using Tri = std::array<std::uint32_t, 3>;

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
