#include "shotpaint/geometry/paint/subdivision.h"

#include <cmath>
#include <string>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

bool node_meets(const SubdivisionForest& forest, NodeId id, const Capsule& region) {
  const auto c = forest.corners(id);
  return region.may_meet_triangle(c[0], c[1], c[2]);
}

// A triangle lies inside a convex region when its three corners do.
bool node_inside(const SubdivisionForest& forest, NodeId id, const Capsule& region) {
  const auto c = forest.corners(id);
  return region.contains(c[0]) && region.contains(c[1]) && region.contains(c[2]);
}

}  // namespace

RefineResult refine_region(SubdivisionForest& forest, const Capsule& region,
                           std::span<const std::uint32_t> roots, const RefineOptions& options) {
  if (!(options.max_edge_length > 0.0) || !std::isfinite(options.max_edge_length)) {
    throw InvalidInputError("the subdivision edge length must be a positive number, got " +
                            std::to_string(options.max_edge_length));
  }
  RefineResult result;
  const std::size_t leaves_before = forest.leaf_count();
  std::vector<NodeId> stack(roots.begin(), roots.end());
  while (!stack.empty()) {
    const NodeId id = stack.back();
    stack.pop_back();
    if (options.already_refined && node_inside(forest, id, *options.already_refined)) continue;
    if (!node_meets(forest, id, region)) continue;
    const ForestNode& n = forest.node(id);
    if (!n.is_leaf()) {
      stack.push_back(n.first_child);
      stack.push_back(n.first_child + 1);
      continue;
    }
    if (forest.longest_edge_length(id) < options.max_edge_length) continue;
    if (!forest.refine_leaf(id)) {
      ++result.blocked;
      continue;
    }
    stack.push_back(id);  // visit its children next
  }
  result.leaves_added = forest.leaf_count() - leaves_before;
  return result;
}

void collect_leaves(const SubdivisionForest& forest, const Capsule& region,
                    std::span<const std::uint32_t> roots, std::vector<NodeId>& out) {
  std::vector<NodeId> stack(roots.begin(), roots.end());
  while (!stack.empty()) {
    const NodeId id = stack.back();
    stack.pop_back();
    if (!node_meets(forest, id, region)) continue;
    const ForestNode& n = forest.node(id);
    if (n.is_leaf()) {
      out.push_back(id);
    } else {
      stack.push_back(n.first_child);
      stack.push_back(n.first_child + 1);
    }
  }
}

}  // namespace shotpaint
