// Inside the B-rep translation units only: cut mode.
#pragma once

#include <vector>

#include "shotpaint/export/cad/brep_part.h"
#include "shotpaint/export/cad/brep_tessellation.h"
#include "shotpaint/export/split/split_options.h"
#include "shotpaint/geometry/boundary/boundary_curves.h"
#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"
#include "split_pieces.h"

namespace shotpaint {

// Each painted region cut off the part along its border: the loops of the
// border (closed curves, or open curves chained at the junctions where
// three materials meet) either swept along one direction into prisms
// (CutSurface::kSweep) or spanned by surfaces (kSpan: a plane or a fitted
// patch across each loop, span_surface.h); kAuto sweeps a region where a
// sweep can cut it (it faces one way and the sweep crosses the surface all
// along its border) and spans it otherwise, and says which. The part is
// split by all of them at once; a piece inside a region's prism is that
// region's (the lowest material's when in several), any other piece takes
// the material painted on most of its share of the part's surface.
Pieces cut_split(const BrepPart& part, const TessellatedPart& mesh, const LeafMesh& painted,
                 const std::vector<SmoothBoundary>& curves, const MaterialTable& materials,
                 const SplitOptions& o);

}  // namespace shotpaint
