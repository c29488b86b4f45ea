#include "shotpaint/geometry/paint/sphere_paint.h"

namespace shotpaint {
namespace {

Vec3 force_at(const ToolSweep& sweep, const Vec3& p) {
  double t = 0.0;
  point_segment_distance_squared(p, sweep.tool.start, sweep.tool.end, &t);
  const Vec3 f = (1.0 - t) * sweep.force_start + t * sweep.force_end;
  return f;
}

// A leaf faces the force when its normal is turned from it by less than 90
// degrees plus this margin's angle (its sine). The paper's test is F.n > 0;
// on a CAD part a side meeting a painted end at a right angle then has F.n
// = 0 to within rounding, and whether each leaf of it passed was the sign
// of that rounding: a dab over the end of a cylinder painted its side in
// rags (boundary 1 to 7 mm from the tool's). Faces turned further away (the
// back of a thin wall, F.n near -1) still do not pass.
constexpr double kSideSlack = 0.0871557427;  // sin(5 degrees)

bool passes_rule(const SubdivisionForest& forest, NodeId leaf, const ToolSweep& sweep) {
  const auto c = forest.corners(leaf);
  if (!sweep.tool.contains(c[0]) || !sweep.tool.contains(c[1]) || !sweep.tool.contains(c[2])) {
    return false;
  }
  // The unit normal's test, without square roots or a second fetch of the
  // corners: n.f > -s |n| |f|.
  const Vec3 centroid = (c[0] + c[1] + c[2]) / 3.0;
  const Vec3 area_normal = (c[1] - c[0]).cross(c[2] - c[0]);
  const Vec3 f = force_at(sweep, centroid);
  const double d = area_normal.dot(f);
  return d > 0.0 ||
         d * d < kSideSlack * kSideSlack * area_normal.squaredNorm() * f.squaredNorm();
}

}  // namespace

PaintResult paint_sweep(SubdivisionForest& forest, const ToolSweep& sweep,
                        std::span<const NodeId> seeds, PaintScratch& scratch) {
  if (scratch.seen.size() < forest.node_capacity()) scratch.seen.resize(forest.node_capacity(), 0);
  scratch.visited.clear();
  scratch.queue.clear();
  auto visit = [&](NodeId id) {
    if (scratch.seen[id]) return;
    scratch.seen[id] = 1;
    scratch.visited.push_back(id);
    if (passes_rule(forest, id, sweep)) scratch.queue.push_back(id);
  };
  for (NodeId seed : seeds) visit(seed);
  PaintResult result;
  while (!scratch.queue.empty()) {
    const NodeId leaf = scratch.queue.back();
    scratch.queue.pop_back();
    ++result.painted_leaves;
    for (NodeId next : forest.node(leaf).neighbor) {
      if (next != kNone) visit(next);
    }
    if (forest.node(leaf).material != sweep.material) {
      forest.set_material(leaf, sweep.material);
      ++result.changed_leaves;
    }
  }
  for (NodeId id : scratch.visited) scratch.seen[id] = 0;
  return result;
}

}  // namespace shotpaint
