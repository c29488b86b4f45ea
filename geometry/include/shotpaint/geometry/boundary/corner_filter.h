// Automatic sharp-corner filtering of a painting (mesh-painting paper,
// Fig. 10): a painted leaf whose three corners all lie on the region's
// boundary and which sticks out with a corner angle below the threshold is
// reverted to the material around it; an unpainted leaf that forms an inward
// notch with an angle below the threshold is filled. Repeats until nothing
// changes. Edits go through SubdivisionForest::set_material, so an attached
// edit log records them (PaintedMesh makes them one undo step).
//
// Precisely: a leaf of material a has a tip at corner v[i] when both of its
// edges meeting there border leaves of one other material b (mesh borders and
// non-manifold edges never count). The tip's angle is the leaf's interior
// angle at v[i]: for a painted leaf sticking out of its region (Fig. 10a,
// V3 between boundary edges V1V3, V3V2) that is the paper's beta, and for an
// unpainted leaf forming a notch of the painted region (Fig. 10b) it is alpha,
// measured inside the notch. A leaf with a tip sharper than the threshold
// takes material b (its sharpest tip's, if it has several). Only leaves whose
// three vertices lie on the boundary can qualify, so materials away from the
// boundary never change; every edit removes at least one boundary edge.
#pragma once

#include <cstddef>

#include "shotpaint/geometry/paint/subdivision_forest.h"

namespace shotpaint {

struct CornerFilterOptions {
  double threshold_degrees = 135.0;  // corners sharper than this are removed; (0, 180]
  std::size_t max_passes = 100;      // safety stop for the repeat-until-stable loop; >= 1
};

struct CornerFilterResult {
  std::size_t reverted = 0;  // painted leaves (material != 0) given the surrounding material
  std::size_t filled = 0;    // unpainted leaves (material 0) given the surrounding material
  std::size_t passes = 0;    // passes run; the last changed nothing unless max_passes stopped it
};

// Throws InvalidInputError for a threshold outside (0, 180] or max_passes 0.
CornerFilterResult filter_sharp_corners(SubdivisionForest& forest,
                                        const CornerFilterOptions& options = {});

}  // namespace shotpaint
