// Splitting a painted CAD part into bodies for multi-shot molding (mesh-
// painting paper, section 7). The painting lives on the part's tessellation;
// its smooth boundary curves are put onto the part's exact faces as edges,
// the faces are split along them, and then either
//   - skin mode: each painted region becomes a body of thickness t under it,
//     the substrate is the part minus the skins; or
//   - cut mode: each closed boundary, swept along a direction, cuts the part
//     into separate volumes.
#pragma once

#include <vector>

#include "shotpaint/export/cad/brep_part.h"
#include "shotpaint/export/cad/brep_tessellation.h"
#include "shotpaint/export/split/split_options.h"
#include "shotpaint/export/split/split_report.h"
#include "shotpaint/geometry/boundary/boundary_curves.h"
#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"

namespace shotpaint {

struct BrepSplitResult {
  BrepPart bodies;  // solids: the substrate first, then the painted materials' bodies
  SplitReport report;
  std::vector<SkinThickness> skin_thickness;  // skin mode: one per painted material
};

// `mesh` is `part`'s tessellation; `painted` is a leaf mesh painted on it (same
// surface) and `curves` its smooth boundaries (smooth_boundaries). Every step
// is checked; a failure throws, naming the step and why, and returns nothing:
// InvalidInputError for bad options, a part that is not valid closed solids,
// nothing painted or a region covering the whole part, a thickness larger
// than the part, open curves in cut mode; TopologyError when a curve cannot
// be put on the faces or an OCCT operation fails.
BrepSplitResult split_part(const BrepPart& part, const TessellatedPart& mesh,
                           const LeafMesh& painted, const std::vector<SmoothBoundary>& curves,
                           const MaterialTable& materials, const SplitOptions& options);

}  // namespace shotpaint
