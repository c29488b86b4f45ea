#include "shotpaint/geometry/sphere_paint.h"

#include <algorithm>

namespace shotpaint {
namespace {

Vec3 force_at(const ToolSweep& sweep, const Vec3& p) {
  double t = 0.0;
  point_segment_distance_squared(p, sweep.tool.start, sweep.tool.end, &t);
  const Vec3 f = (1.0 - t) * sweep.force_start + t * sweep.force_end;
  return f;
}

bool passes_rule(const SubdivisionForest& forest, NodeId leaf, const ToolSweep& sweep) {
  const auto c = forest.corners(leaf);
  if (!sweep.tool.contains(c[0]) || !sweep.tool.contains(c[1]) || !sweep.tool.contains(c[2])) {
    return false;
  }
  const Vec3 centroid = (c[0] + c[1] + c[2]) / 3.0;
  return forest.normal(leaf).dot(force_at(sweep, centroid)) > 0.0;
}

}  // namespace

PaintResult paint_sweep(SubdivisionForest& forest, const ToolSweep& sweep,
                        std::span<const NodeId> candidates, std::span<const NodeId> seeds) {
  // Leaves passing the rule, sorted for binary search; the flood fill only
  // walks through these.
  std::vector<NodeId> eligible;
  eligible.reserve(candidates.size());
  for (NodeId leaf : candidates) {
    if (passes_rule(forest, leaf, sweep)) eligible.push_back(leaf);
  }
  std::sort(eligible.begin(), eligible.end());
  eligible.erase(std::unique(eligible.begin(), eligible.end()), eligible.end());
  std::vector<char> reached(eligible.size(), 0);
  auto index_of = [&](NodeId id) -> long {
    auto it = std::lower_bound(eligible.begin(), eligible.end(), id);
    return (it != eligible.end() && *it == id) ? it - eligible.begin() : -1;
  };

  std::vector<NodeId> queue;
  for (NodeId seed : seeds) {
    const long i = index_of(seed);
    if (i >= 0 && !reached[i]) {
      reached[i] = 1;
      queue.push_back(seed);
    }
  }
  PaintResult result;
  while (!queue.empty()) {
    const NodeId leaf = queue.back();
    queue.pop_back();
    ++result.painted_leaves;
    for (NodeId next : forest.node(leaf).neighbor) {
      if (next == kNone) continue;
      const long i = index_of(next);
      if (i >= 0 && !reached[i]) {
        reached[i] = 1;
        queue.push_back(next);
      }
    }
  }
  for (std::size_t i = 0; i < eligible.size(); ++i) {
    if (!reached[i]) continue;
    if (forest.node(eligible[i]).material != sweep.material) {
      forest.set_material(eligible[i], sweep.material);
      ++result.changed_leaves;
    }
  }
  return result;
}

}  // namespace shotpaint
