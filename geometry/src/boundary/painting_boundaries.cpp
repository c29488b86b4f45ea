#include "shotpaint/geometry/boundary/painting_boundaries.h"

namespace shotpaint {

PaintingBoundaries smooth_painting_boundaries(
    PaintedMesh& painting, const PaintingBoundaryOptions& options,
    const std::function<void(const std::string&)>& on_step) {
  auto step = [&](const char* name) {
    if (on_step) on_step(name);
  };
  painting.settle();
  PaintingBoundaries out;
  if (options.filter_corners) {
    step("filtering sharp corners");
    // The filter's edits (and the merges they allow) are taken back once the
    // leaves are out: the painting and its history stay as they were, and no
    // copy of a large forest is made unless it is to be kept.
    painting.edit_then_take_back(
        [&](SubdivisionForest& forest) {
          out.corners = filter_sharp_corners(forest, options.corners);
        },
        [&](const SubdivisionForest& filtered) {
          out.leaves = extract_leaf_mesh(filtered);
          if (options.keep_filtered) out.filtered = filtered;
        });
  } else {
    out.leaves = extract_leaf_mesh(painting.forest());
  }
  step("tracing and smoothing the boundaries");
  out.curves = smooth_boundaries(out.leaves, painting.surface(), options.curves);
  return out;
}

}  // namespace shotpaint
