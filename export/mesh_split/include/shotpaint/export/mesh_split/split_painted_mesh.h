// The whole route from a painted closed mesh (a scan) to its bodies, as the
// command line, the Python module and the workbench run it: the painting's
// smooth boundaries (smooth_painting_boundaries), its leaves repainted to
// them (repaint_to_curves) and the mesh split along them with CGAL
// (split_mesh).
#pragma once

#include "shotpaint/export/mesh_split/mesh_split.h"
#include "shotpaint/geometry/boundary/painting_boundaries.h"

namespace shotpaint {

struct PaintedMeshSplit {
  PaintingBoundaries boundaries;  // what the mesh was split along
  LeafMesh repainted;             // the leaves cut along the curves, as split
  MeshSplitResult split;
};

// options.on_step hears every step: the boundaries', then "repainting to the
// curves" and "splitting with CGAL". Throws what those steps throw.
PaintedMeshSplit split_painted_mesh(PaintedMesh& painting, const MaterialTable& materials,
                                    const SplitOptions& options,
                                    const PaintingBoundaryOptions& boundaries = {});

}  // namespace shotpaint
