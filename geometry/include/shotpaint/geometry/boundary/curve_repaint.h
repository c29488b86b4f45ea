// Repainting to the smooth curves: the leaf triangles are cut along each
// smooth boundary and every piece takes the material on its side, so the
// painted regions' boundaries become exactly the smooth curves (and the
// painted area stops being a staircase). The result is a new, finer mesh.
#pragma once

#include <cstddef>
#include <vector>

#include "shotpaint/geometry/boundary/boundary_curves.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"

namespace shotpaint {

struct RepaintOptions {
  // Cut points closer than this (relative to the part's diagonal) to an
  // existing vertex, edge or cut point snap to it, so pieces never shrink to
  // rounding noise.
  double snap_fraction = 1e-9;
  // The same relative to the edge or triangle the point lies on; the larger
  // of the two distances applies.
  double edge_snap_fraction = 1e-6;
  // Curve points farther than this (relative to the diagonal) from the leaf
  // surface are refused.
  double surface_fraction = 1e-6;
};

struct RepaintResult {
  LeafMesh mesh;                  // cut mesh; base_of still names the original base triangle
  std::size_t cut_triangles = 0;  // leaf triangles the curves crossed
};

// Precondition: `curves` were made from `leaves` (smooth_boundaries): their
// points lie on the leaves and their traced vertices are leaf vertices. The
// result is conforming (closed if the input was) and pieces no curve bounds
// keep their material; where two curves run on one line with a material
// between them, that strip of no width drops out. Work stays near the curves
// besides one pass over the mesh. Throws InvalidInputError when a curve
// cannot be followed across the mesh (it leaves the surface, or crosses itself
// or another curve other than at shared ends), or for bad options or arrays.
RepaintResult repaint_to_curves(const LeafMesh& leaves, const std::vector<SmoothBoundary>& curves,
                                const RepaintOptions& options = {});

}  // namespace shotpaint
