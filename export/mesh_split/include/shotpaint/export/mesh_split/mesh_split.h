// Splitting a painted, closed triangle mesh (a scanned part) into bodies for
// multi-shot molding, with CGAL's corefinement Booleans. This header is plain:
// CGAL stays inside mesh_split_cgal.cpp.
#pragma once

#include <vector>

#include "shotpaint/export/formats/mesh_body.h"
#include "shotpaint/export/split/split_options.h"
#include "shotpaint/export/split/split_report.h"
#include "shotpaint/geometry/boundary/boundary_curves.h"
#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"

namespace shotpaint {

struct MeshSplitResult {
  std::vector<MeshBody> bodies;  // the substrate (material 0) first
  SplitReport report;
};

// `painted` is the part's leaf mesh after repainting to the curves (closed,
// manifold; every triangle's material is its shot); `curves` are its smooth
// boundaries (cut mode: each closed; the mesh's border along it is swept).
// Returns the substrate ("substrate", material 0) first, then one body per
// painted material in id order, "<material> skin" or "<material> (cut)" (a
// material painted in several patches: one body of several pieces). Throws
// InvalidInputError naming the problem, before any Boolean, for: bad options,
// a mesh that self-intersects or does not bound a volume, nothing painted, a
// region covering the whole part, a thickness not thinner than the part, an
// open curve; and, naming the material, for a thickness the curvature cannot
// take or a curve that folds seen along the cut direction. TopologyError when
// a Boolean fails or a body would pinch (naming the step). Every returned body
// is closed and free of self-intersections (checked after rounding).
MeshSplitResult split_mesh(const LeafMesh& painted, const std::vector<SmoothBoundary>& curves,
                           const MaterialTable& materials, const SplitOptions& options);

}  // namespace shotpaint
