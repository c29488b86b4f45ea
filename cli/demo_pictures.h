// The demo's pictures: the painted part, and the split bodies pulled apart.
#pragma once

#include <filesystem>
#include <vector>

#include "shotpaint/export/formats/mesh_body.h"
#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"

namespace shotpaint::cli {

// The leaf mesh, each triangle in its material's colour.
void picture_of_painting(const LeafMesh& painted, const MaterialTable& materials,
                         const std::filesystem::path& png);

// The bodies in their materials' colours, each but the first (the
// substrate) moved away from it, so that the skins show as separate parts.
void picture_of_bodies(const std::vector<MeshBody>& bodies, const std::filesystem::path& png);

}  // namespace shotpaint::cli
