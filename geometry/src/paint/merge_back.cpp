#include "shotpaint/geometry/paint/merge_back.h"

namespace shotpaint {
namespace {

bool meets(const SubdivisionForest& forest, NodeId id, const Capsule& region) {
  const auto c = forest.corners(id);
  return region.may_meet_triangle(c[0], c[1], c[2]);
}

// Both children are leaves of one material: the cheap half of try_merge, so
// that families that cannot merge now are dropped before any region test
// (they are queued again when a child changes).
bool children_uniform(const SubdivisionForest& forest, const ForestNode& n) {
  const ForestNode& c0 = forest.node(n.first_child);
  const ForestNode& c1 = forest.node(n.first_child + 1);
  return c0.is_leaf() && c1.is_leaf() && c0.material == c1.material;
}

}  // namespace

std::size_t merge_uniform(SubdivisionForest& forest, std::vector<NodeId>& candidates,
                          const MergeOptions& options, std::vector<NodeId>* deferred) {
  const Capsule* keep = options.keep;
  std::size_t merges = 0;
  for (std::size_t visits = 0; !candidates.empty() && visits < options.max_visits; ++visits) {
    const NodeId id = candidates.back();
    candidates.pop_back();
    if (id >= forest.node_capacity()) continue;
    const ForestNode& n = forest.node(id);
    if (!n.alive || n.is_leaf() || !children_uniform(forest, n)) continue;
    const NodeId partner = forest.partner_of(id);
    if (keep && (meets(forest, id, *keep) || (partner != kNone && meets(forest, partner, *keep)))) {
      if (deferred) deferred->push_back(id);
      continue;
    }
    if (!forest.try_merge(id)) continue;
    ++merges;
    const NodeId parent = forest.node(id).parent;
    if (parent != kNone) candidates.push_back(parent);
    if (partner != kNone) {
      const NodeId partner_parent = forest.node(partner).parent;
      if (partner_parent != kNone) candidates.push_back(partner_parent);
    }
  }
  return merges;
}

std::size_t merge_everywhere(SubdivisionForest& forest) {
  std::vector<NodeId> internal;
  for (NodeId id = 0; id < forest.node_capacity(); ++id) {
    const ForestNode& n = forest.node(id);
    if (n.alive && !n.is_leaf()) internal.push_back(id);
  }
  return merge_uniform(forest, internal);
}

}  // namespace shotpaint
