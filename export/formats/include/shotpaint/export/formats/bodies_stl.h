// Bodies as STL files, one per body, for slicers that take one mesh per tool.
#pragma once

#include <filesystem>
#include <vector>

#include "shotpaint/export/formats/mesh_body.h"

namespace shotpaint {

// Writes one binary STL per body into `folder` (created if missing), named
// "<index>_<name>.stl" (index from 0, in body order) with the name reduced to
// letters, digits, '-' and '_' (other runs become one '_', at most 64).
// Returns the paths in body order. Throws InvalidInputError for an empty list
// or a body with no triangles, IoError when a file cannot be written; on any
// failure the files this call wrote are removed again.
std::vector<std::filesystem::path> write_bodies_stl(const std::filesystem::path& folder,
                                                    const std::vector<MeshBody>& bodies);

}  // namespace shotpaint
