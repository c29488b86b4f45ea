// Bodies as a 3MF package: one object per body, and one base-materials group
// naming each body's material with its display colour, so slicers and CAD
// tools show which body is which shot.
#pragma once

#include <filesystem>
#include <vector>

#include "shotpaint/export/formats/mesh_body.h"

namespace shotpaint {

// Writes `bodies` (core 3MF, millimetres): a <basematerials> group with one
// <base name displaycolor> per distinct material id (in id order), and per
// body an object named after it whose pid/pindex point at its material, all
// placed in the build. Throws InvalidInputError, before writing, for an empty
// list, a body with no triangles, a mesh that is not closed and consistently
// oriented (every directed edge once, its reverse once) or whose signed volume
// is not positive, or two bodies giving one material id different names or
// colours (naming the body); IoError when the file cannot be written. Atomic:
// on failure nothing is left behind.
void write_bodies_3mf(const std::filesystem::path& path, const std::vector<MeshBody>& bodies);

// Reads a 3MF written by write_bodies_3mf (or any core 3MF whose objects are
// meshes): one body per object, named by the object, with the material its
// pid/pindex give (id = its index in the group + 1, so the ids written come
// back renumbered 1..n in id order; the base material 0, unnamed, when it has
// none). Item and component transforms and the unit are applied (result in
// mm). Throws IoError or ParseError (file, part/element, what).
std::vector<MeshBody> read_bodies_3mf(const std::filesystem::path& path);

}  // namespace shotpaint
