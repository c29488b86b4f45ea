// Checks shared by the writers of painted leaf meshes (PLY, OBJ).
#pragma once

#include <string>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"

namespace shotpaint {

// One material per triangle, every material in the table, every index a
// vertex; else InvalidInputError naming `writer` and the first fault.
inline void require_writable(const LeafMesh& leaves, const std::string& writer) {
  const TriangleMesh& mesh = leaves.mesh;
  if (leaves.materials.size() != mesh.triangles.size()) {
    throw InvalidInputError(writer + ": " + std::to_string(leaves.materials.size()) +
                            " materials for " + std::to_string(mesh.triangles.size()) +
                            " triangles");
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Material m = leaves.materials[t];
    if (m >= kMaterialCount) {
      throw InvalidInputError(writer + ": triangle " + std::to_string(t) + " has material " +
                              std::to_string(m) + ", beyond the table's " +
                              std::to_string(kMaterialCount));
    }
    for (std::uint32_t v : mesh.triangles[t]) {
      if (v >= mesh.positions.size()) {
        throw InvalidInputError(writer + ": triangle " + std::to_string(t) + " refers to vertex " +
                                std::to_string(v));
      }
    }
  }
}

}  // namespace shotpaint
