// A painting's smooth region boundaries, made the one way every command and
// tool makes them (mesh-painting paper, sections 5 and 6): the painting is
// settled, its sharp painted corners are filtered (Fig. 10), its leaves are
// extracted, and the boundaries between materials are traced, smoothed and
// put on the surface. The split into bodies, the boundary curves the command
// line writes and the workbench's wires all start from this.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "shotpaint/geometry/boundary/boundary_curves.h"
#include "shotpaint/geometry/boundary/corner_filter.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint {

struct PaintingBoundaryOptions {
  // The paper filters sharp corners before tracing; the command line's
  // `--no-corner-filter` and the Python module's boundaries() turn it off.
  bool filter_corners = true;
  CornerFilterOptions corners;  // sharper than 135 degrees
  BoundaryOptions curves;
  // Keep the forest as the corner filter left it (PaintingBoundaries::filtered),
  // e.g. to save that painting.
  bool keep_filtered = false;
};

struct PaintingBoundaries {
  LeafMesh leaves;                            // the painting's leaves, after the corner filter
  std::vector<SmoothBoundary> curves;         // their boundaries (smooth_boundaries)
  std::optional<CornerFilterResult> corners;  // what the filter changed; empty when it was off
  std::optional<SubdivisionForest> filtered;  // with keep_filtered and the filter on
};

// Settles `painting` (the merges a stroke left pending), then filters, traces
// and smooths. The painting itself, and its undo history, are not changed:
// the filter's edits, and the merges of the families they leave uniform (as
// after a painting step), are taken back once the leaves are extracted
// (PaintedMesh::edit_then_take_back). `on_step` is called with
// "filtering sharp corners" and "tracing and smoothing the boundaries" as
// those steps start. Throws what filter_sharp_corners and smooth_boundaries
// throw for bad options or a surface they cannot follow; a painting with no
// boundaries gives no curves, not an error.
PaintingBoundaries smooth_painting_boundaries(
    PaintedMesh& painting, const PaintingBoundaryOptions& options = {},
    const std::function<void(const std::string&)>& on_step = {});

}  // namespace shotpaint
