// Writing the leaf mesh as Wavefront OBJ with a material library (MTL): one
// group per material, each with its name and display colour, for viewers and
// tools that take OBJ (Blender, MeshLab, most renderers).
#pragma once

#include <filesystem>

#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"

namespace shotpaint {

// Writes `path` (.obj) and beside it the same name with .mtl, both
// atomically (the library first). Vertices print in shortest round-trip
// form; faces come grouped by material, in id order. Only materials in use
// are listed; MTL names are "m<id>_<name>" with spaces as underscores, so
// they stay one word and unique. Throws InvalidInputError for a material or
// vertex index out of range, IoError when a file cannot be written.
void write_colored_obj(const std::filesystem::path& path, const LeafMesh& leaves,
                       const MaterialTable& materials);

// The MTL name write_colored_obj gives a material.
std::string obj_material_name(Material id, const std::string& name);

}  // namespace shotpaint
