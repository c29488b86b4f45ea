#include "shotpaint/geometry/paint/leaf_mesh.h"

namespace shotpaint {

LeafMesh extract_leaf_mesh(const SubdivisionForest& forest) {
  LeafMesh out;
  std::vector<std::uint32_t> compact(forest.vertex_capacity(), kNone);
  // Reserved up front: growing these by doubling would copy them and fault
  // in their pages twice over, which on a million leaves costs more than the walk.
  out.mesh.positions.reserve(forest.live_vertex_count());
  out.mesh.triangles.reserve(forest.leaf_count());
  out.materials.reserve(forest.leaf_count());
  out.base_of.reserve(forest.leaf_count());
  for (NodeId root = 0; root < forest.base_triangle_count(); ++root) {
    forest.for_each_leaf(root, [&](NodeId leaf) {
      const ForestNode& n = forest.node(leaf);
      Tri t;
      for (int k = 0; k < 3; ++k) {
        std::uint32_t& c = compact[n.v[k]];
        if (c == kNone) {
          c = static_cast<std::uint32_t>(out.mesh.positions.size());
          out.mesh.positions.push_back(forest.position(n.v[k]));
        }
        t[k] = c;
      }
      out.mesh.triangles.push_back(t);
      out.materials.push_back(n.material);
      out.base_of.push_back(root);
    });
  }
  return out;
}

std::array<double, kMaterialCount> leaf_material_areas(const LeafMesh& leaves) {
  std::array<double, kMaterialCount> areas{};
  for (std::size_t t = 0; t < leaves.mesh.triangles.size(); ++t) {
    if (leaves.materials[t] >= kMaterialCount) continue;
    const Tri& q = leaves.mesh.triangles[t];
    const Vec3& a = leaves.mesh.positions[q[0]];
    areas[leaves.materials[t]] +=
        0.5 * (leaves.mesh.positions[q[1]] - a).cross(leaves.mesh.positions[q[2]] - a).norm();
  }
  return areas;
}

Vec3 painted_normal_sum(const LeafMesh& leaves, Material material) {
  Vec3 sum = Vec3::Zero();
  for (std::size_t t = 0; t < leaves.mesh.triangles.size(); ++t) {
    if (leaves.materials[t] != material) continue;
    const Tri& q = leaves.mesh.triangles[t];
    const Vec3& a = leaves.mesh.positions[q[0]];
    sum += (leaves.mesh.positions[q[1]] - a).cross(leaves.mesh.positions[q[2]] - a);
  }
  return sum;
}

}  // namespace shotpaint
