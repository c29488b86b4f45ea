// Local dynamic subdivision (mesh-painting paper, section 4): before a brush
// sample paints, every leaf meeting its influence region is bisected until its
// longest edge is below d'. Only leaves meeting the region are visited, so a
// dab inside a huge triangle costs the same as one inside a small triangle
// (the paper's "influence triangle" falls out of the descent).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "shotpaint/geometry/paint/subdivision_forest.h"
#include "shotpaint/geometry/primitive_distance.h"

namespace shotpaint {

struct RefineOptions {
  double max_edge_length = 0.0;  // d'; must be > 0
  // A region already refined to the same max_edge_length (the previous sample's
  // influence region): subtrees lying entirely inside it are skipped.
  std::optional<Capsule> already_refined;
};

struct RefineResult {
  std::size_t leaves_added = 0;  // net new leaves, propagation outside the region included
  std::size_t blocked = 0;  // leaves left coarse because a locked (non-manifold) edge stops them
};

// Refines the trees of `roots` (base triangles that may meet `region`).
// "Meeting" is Capsule::may_meet_triangle: every leaf that truly meets the
// region ends shorter than max_edge_length, and so do a few just outside.
// Every bisection keeps the leaf mesh conforming. Throws InvalidInputError
// when max_edge_length is not a positive finite number.
RefineResult refine_region(SubdivisionForest& forest, const Capsule& region,
                           std::span<const std::uint32_t> roots, const RefineOptions& options);

// Appends the leaves of `roots` that may meet `region` (same test) to `out`.
void collect_leaves(const SubdivisionForest& forest, const Capsule& region,
                    std::span<const std::uint32_t> roots, std::vector<NodeId>& out);

}  // namespace shotpaint
