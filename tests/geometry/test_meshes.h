// Small meshes built in code, shared by the kernel tests.
#pragma once

#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint::test {

// Closed axis-aligned cube [origin, origin + size]^3: 8 vertices, 12 triangles,
// all oriented outward.
inline TriangleMesh make_cube(const Vec3& origin = Vec3::Zero(), double size = 1.0) {
  TriangleMesh mesh;
  for (int k = 0; k < 8; ++k) {
    mesh.positions.push_back(origin + size * Vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1));
  }
  // Corner k has x = bit 0, y = bit 1, z = bit 2.
  mesh.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},   // z = 0, z = 1
                    {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},   // y = 0, y = 1
                    {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};  // x = 0, x = 1
  return mesh;
}

// `a` followed by `b`, with b's indices shifted past a's vertices.
inline TriangleMesh concatenate(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh mesh = a;
  const auto offset = static_cast<std::uint32_t>(a.positions.size());
  mesh.positions.insert(mesh.positions.end(), b.positions.begin(), b.positions.end());
  for (const Tri& t : b.triangles)
    mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return mesh;
}

}  // namespace shotpaint::test
