#include "shotpaint/geometry/boundary/painting_boundaries.h"

#include <utility>

#include "shotpaint/geometry/paint/edit_log.h"
#include "shotpaint/geometry/paint/merge_back.h"

namespace shotpaint {
namespace {

// The parents of the leaves the filter repainted, each once, in the order
// the edits came: what PaintedMesh would queue for merging after a step.
std::vector<NodeId> merge_candidates(const SubdivisionForest& forest, const EditLog& log) {
  std::vector<NodeId> out;
  std::vector<bool> queued(forest.node_capacity(), false);
  for (const ForestEdit& e : log) {
    if (e.kind != ForestEdit::Kind::kSetMaterial) continue;
    const NodeId parent = forest.node(e.first).parent;
    if (parent == kNone || queued[parent]) continue;
    queued[parent] = true;
    out.push_back(parent);
  }
  return out;
}

}  // namespace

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
    SubdivisionForest forest = painting.forest();
    forest.track_changes(false);
    EditLog log;
    forest.attach_log(&log);
    out.corners = filter_sharp_corners(forest, options.corners);
    forest.attach_log(nullptr);
    std::vector<NodeId> candidates = merge_candidates(forest, log);
    merge_uniform(forest, candidates);
    out.leaves = extract_leaf_mesh(forest);
    if (options.keep_filtered) out.filtered = std::move(forest);
  } else {
    out.leaves = extract_leaf_mesh(painting.forest());
  }
  step("tracing and smoothing the boundaries");
  out.curves = smooth_boundaries(out.leaves, painting.surface(), options.curves);
  return out;
}

}  // namespace shotpaint
