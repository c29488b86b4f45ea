// Writing the leaf mesh as binary PLY with a colour per face, for any viewer.
#pragma once

#include <filesystem>

#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"

namespace shotpaint {

// Binary little-endian PLY: float x,y,z vertices; faces with a uchar list of
// int indices, uchar red/green/blue and a uchar material id. Written atomically.
void write_colored_ply(const std::filesystem::path& path, const LeafMesh& leaves,
                       const MaterialTable& materials);

}  // namespace shotpaint
