// The painted mesh as plain arrays: the forest's leaves with compact vertex
// indices, each triangle's material and the base triangle it came from.
#pragma once

#include <vector>

#include "shotpaint/geometry/subdivision_forest.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

struct LeafMesh {
  TriangleMesh mesh;
  std::vector<Material> materials;        // one per triangle
  std::vector<std::uint32_t> base_of;     // one per triangle: index of its base triangle
};

// Collects every leaf, tree by tree in base order, depth first.
LeafMesh extract_leaf_mesh(const SubdivisionForest& forest);

}  // namespace shotpaint
