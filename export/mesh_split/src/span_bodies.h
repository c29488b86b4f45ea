// Cut-through by spanning surfaces, for meshes (plain, no CGAL): each
// painted patch is closed by a surface spanning its border, which makes the
// patch's body; the rest of the surface, closed by the same surfaces
// reversed, makes the substrate. No Booleans: the bodies are the painted
// mesh's own triangles and the spanning patches, sharing the border's
// vertices.
#pragma once

#include <map>
#include <vector>

#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

struct SpannedBodies {
  TriangleMesh substrate;
  std::map<Material, TriangleMesh> bodies;  // all of a material's patches in one mesh
};

// `part` is the closed, outward mesh whose triangles carry `materials`.
// Every edge-connected patch of one painted material must border only the
// substrate, along one loop: a patch bordering another material, one with
// holes or round the part (more loops), or whose border touches itself, is
// refused with InvalidInputError saying which and where. TopologyError when
// no surface spans a border. The bodies are not checked here (closed by
// construction; whether a spanning surface stays inside the part is for the
// caller to check).
// `fair`: as span_loop's.
SpannedBodies split_by_spanning_surfaces(const TriangleMesh& part,
                                         const std::vector<Material>& materials,
                                         const MaterialTable& names, bool fair = true);

}  // namespace shotpaint
