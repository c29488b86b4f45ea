// A POV-Ray scene (SDL text) showing meshes: one mesh2 per mesh with its
// colours, a camera framing all of them, lights and a floor shadow-catcher.
#pragma once

#include <ostream>
#include <vector>

#include "shotpaint/export/render/render_png.h"

namespace shotpaint {

// Writes the scene for `meshes` to `out`. Preconditions: options checked,
// at least one triangle in all. Degenerate triangles are left out (POV-Ray
// warns on them). With options.crease_angle_deg > 0 each mesh2 carries corner
// normals (normal_vectors, normal_indices), smooth across flatter edges.
void write_pov_scene(std::ostream& out, const std::vector<RenderMesh>& meshes,
                     const RenderOptions& options);

}  // namespace shotpaint
