// The painted mesh as plain arrays: the forest's leaves with compact vertex
// indices, each triangle's material and the base triangle it came from.
#pragma once

#include <array>
#include <vector>

#include "shotpaint/geometry/paint/subdivision_forest.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

struct LeafMesh {
  TriangleMesh mesh;
  std::vector<Material> materials;     // one per triangle
  std::vector<std::uint32_t> base_of;  // one per triangle: index of its base triangle
};

// Collects every leaf, tree by tree in base order, depth first.
LeafMesh extract_leaf_mesh(const SubdivisionForest& forest);

// Area per material over the triangles (a material id >= kMaterialCount
// counts nowhere).
std::array<double, kMaterialCount> leaf_material_areas(const LeafMesh& leaves);

// The sum of (b - a) x (c - a) over the triangles painted with `material`:
// their area-weighted normal, twice their area long on a flat region, zero
// when none is painted with it.
Vec3 painted_normal_sum(const LeafMesh& leaves, Material material);

}  // namespace shotpaint
