// Splitting a painted CAD part into bodies for multi-shot molding (mesh-
// painting paper, section 7). The painting lives on the part's tessellation;
// its smooth boundary curves are put onto the part's exact faces as edges,
// the faces are split along them, and then either
//   - skin mode: each painted region becomes a body of thickness t under it,
//     the substrate is the part minus the skins; or
//   - cut mode: each closed boundary, swept along a direction, cuts the part
//     into separate volumes.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "brep_part.h"
#include "brep_tessellation.h"
#include "shotpaint/geometry/boundary_curves.h"
#include "shotpaint/geometry/leaf_mesh.h"
#include "shotpaint/geometry/materials.h"
#include "split_report.h"

namespace shotpaint {

struct BrepSplitOptions {
  SplitMode mode = SplitMode::kSkin;
  // Skin thickness in model units: > 0, finite, thinner than the part.
  // Default 1.5 mm, a usual soft-touch overmold.
  double thickness = 1.5;
  // Cut mode: sweep direction; zero means each region's mean normal.
  Vec3 direction = Vec3::Zero();
  // Called with a step's name as each step starts (for progress display).
  std::function<void(const std::string&)> on_step;
};

// Skin mode: the thickness measured along inward rays from the painted
// faces to the skin's inner face (side walls at the border left out).
struct SkinThickness {
  std::string material;
  std::size_t samples = 0;
  double min = 0.0, median = 0.0, max = 0.0;
};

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
                           const MaterialTable& materials, const BrepSplitOptions& options);

}  // namespace shotpaint
