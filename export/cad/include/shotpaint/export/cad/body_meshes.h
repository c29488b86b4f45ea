// The bodies of a B-rep split as meshes, for STL and 3MF.
#pragma once

#include <vector>

#include "shotpaint/export/cad/brep_part.h"
#include "shotpaint/export/cad/brep_tessellation.h"
#include "shotpaint/export/formats/mesh_body.h"

namespace shotpaint {

// Tessellates each solid of `bodies` on its own (closed, outward) and gives it
// the body's name and material (the base material when it has none).
std::vector<MeshBody> body_meshes(const BrepPart& bodies, const TessellationOptions& options = {});

}  // namespace shotpaint
