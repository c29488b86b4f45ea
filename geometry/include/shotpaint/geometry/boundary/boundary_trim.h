// Semi-automatic trimming of a painted region (mesh-painting paper, section 5,
// Fig. 9c): the user marks a stretch of the region's boundary by two points on
// it and draws a line on the surface between them; the region is trimmed (line
// inside it) or extended (line outside it) so that the stretch follows the line.
// The leaves near the line are refined first so the new boundary is within one
// leaf of the line. Edits go through refine_leaf and set_material, so
// PaintedMesh::edit_as_step makes the trim one undo step.
#pragma once

#include <cstddef>
#include <vector>

#include "shotpaint/geometry/paint/subdivision_forest.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"

namespace shotpaint {

struct TrimRequest {
  Vec3 from = Vec3::Zero();  // near the region's boundary: where the stretch starts
  Vec3 to = Vec3::Zero();    // near the same boundary curve: where it ends
  // The new course of the stretch: points on the surface, from `from` to `to`
  // (a line drawn the other way round is reversed). Gaps between its ends and
  // the boundary are closed by straight segments.
  std::vector<Vec3> line;
  Material region = 1;  // the material being trimmed or extended
};

struct TrimOptions {
  double max_edge_length = 0.0;  // d' for leaves near the line; must be > 0
  // Leaves within refine_factor * max_edge_length of the line are refined; >= 1.
  double refine_factor = 2.0;
  // from and to may lie up to snap_factor * max_edge_length from the boundary,
  // and line points as far from the surface; > 0.
  double snap_factor = 2.0;
};

struct TrimResult {
  std::size_t trimmed = 0;       // leaves of the region given the material across the stretch
  std::size_t extended = 0;      // leaves given the region's material
  std::size_t leaves_added = 0;  // by refinement near the line
  Material other = 0;            // the material across the stretch
  double stretch_length = 0.0;   // length of the boundary stretch that was replaced
};

// Replaces the stretch of `request.region`'s boundary between the boundary
// vertices nearest `from` and `to` by the line. On a closed boundary curve the
// way round that stays nearer the line is taken. Precondition: `surface` was
// built from the forest's base mesh (PaintedMesh::surface()). Throws
// InvalidInputError, before changing anything, for bad options, a line that is
// empty or off the surface, from/to not near a boundary of the region, from and
// to on different boundary curves or at the same point; TopologyError when the
// boundary cannot be traced.
TrimResult trim_boundary(SubdivisionForest& forest, const TriangleBvh& surface,
                         const TrimRequest& request, const TrimOptions& options);

}  // namespace shotpaint
