// Optional clean-up before painting (mesh-painting paper, section 4): flip
// edges to get rid of long thin triangles and collapse very short edges, but
// only where the surface moves by less than a tolerance.
#pragma once

#include <cstddef>

#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

struct PreprocessOptions {
  // Largest allowed distance between the surface before and after, as a
  // fraction of the bounding-box diagonal.
  double surface_tolerance = 1e-4;
  // Edges shorter than this fraction of the mean edge length are collapsed.
  double short_edge_fraction = 0.05;
  // A flip is done only when it raises the smaller minimum angle of the two
  // triangles by at least this much (degrees).
  double min_angle_gain_deg = 1.0;
  int max_passes = 5;
};

struct PreprocessReport {
  std::size_t edges_flipped = 0;
  std::size_t edges_collapsed = 0;
  std::size_t triangles_before = 0;
  std::size_t triangles_after = 0;
  double min_angle_before_deg = 0.0;
  double min_angle_after_deg = 0.0;
  double max_surface_deviation = 0.0;  // measured, absolute units
};

// Edits `mesh` in place (through OpenMesh); boundary and feature edges (dihedral
// angle above 30 degrees) are never flipped, and no edit changes the topology
// type (closed stays closed, no new non-manifold edges).
PreprocessReport preprocess_mesh(TriangleMesh& mesh, const PreprocessOptions& options = {});

}  // namespace shotpaint
