// A body of a split as a triangle mesh: what STL and 3MF files carry.
#pragma once

#include <string>

#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

struct MeshBody {
  std::string name;       // e.g. "substrate", "TPE grip skin"
  MaterialInfo material;  // id, name and display colour of the molding material
  TriangleMesh mesh;      // closed and outward facing
};

}  // namespace shotpaint
