// PrusaSlicer's per-triangle painting string (`slic3rpe:mmu_segmentation`):
// a depth-first tree of 4-bit nodes written as upper-case hex, reversed.
// Split node: split_sides | special_side << 2, children in reverse order.
// Leaf: state << 2 for state < 3, otherwise 0xC followed by state - 3.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "shotpaint/geometry/paint/subdivision_forest.h"

namespace shotpaint {

// A decoded tree, independent of any mesh: nodes in depth-first order, first
// child first. split_sides is 0 for a leaf; children of node i follow it.
struct PaintTreeNode {
  std::uint8_t split_sides = 0;  // 0 leaf, 1..3
  std::uint8_t special_side = 0;
  Material state = 0;  // leaves only
};
using PaintTree = std::vector<PaintTreeNode>;

std::string encode_paint_tree(const PaintTree& tree);
// Throws ParseError(where = "triangle N") on a bad digit, truncation or a state > 15.
PaintTree decode_paint_tree(std::string_view text, std::size_t triangle_index);

// Material m prints with tool T<m>: the base (0) is PrusaSlicer's state 0, the
// object's own extruder (extruder 1 = T0); paint m is state m + 1 (extruder
// m + 1 = T<m>). prusa_state_of throws InvalidInputError for m > 14, which has
// no state. Reading, states 0 and 1 both mean extruder 1, the base.
Material prusa_state_of(Material material);
Material material_of_prusa_state(Material state);

// The tree of one base triangle of the forest (only one-split nodes occur),
// leaf states from prusa_state_of.
PaintTree paint_tree_of(const SubdivisionForest& forest, NodeId root);
// An unpainted, unsplit triangle needs no attribute: returns "" for it.
std::string mmu_segmentation_of(const SubdivisionForest& forest, NodeId root);

// Rebuilds the painting of every base triangle from its tree (trees[i] for
// root i, empty tree = unpainted leaf). Trees written by Shotpaint are
// conforming longest-edge trees and are rebuilt exactly; any other split
// layout (PrusaSlicer's own T-junction trees) is resampled: the forest is
// refined where the tree is finer and each leaf takes the state found at its
// centroid. Leaf materials come from material_of_prusa_state. Returns the
// number of trees that had to be resampled.
std::size_t apply_paint_trees(SubdivisionForest& forest, const std::vector<PaintTree>& trees);

}  // namespace shotpaint
