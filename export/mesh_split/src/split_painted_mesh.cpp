#include "shotpaint/export/mesh_split/split_painted_mesh.h"

#include "shotpaint/geometry/boundary/curve_repaint.h"

namespace shotpaint {

PaintedMeshSplit split_painted_mesh(PaintedMesh& painting, const MaterialTable& materials,
                                    const SplitOptions& options,
                                    const PaintingBoundaryOptions& boundaries) {
  PaintedMeshSplit out;
  out.boundaries = smooth_painting_boundaries(painting, boundaries, options.on_step);
  report_step(options, "repainting to the curves");
  out.repainted = repaint_to_curves(out.boundaries.leaves, out.boundaries.curves).mesh;
  report_step(options, "splitting with CGAL");
  out.split = split_mesh(out.repainted, out.boundaries.curves, materials, options);
  return out;
}

}  // namespace shotpaint
