// The sphere tool's painting rule (mesh-painting paper, section 4, Fig. 7): a
// leaf takes the brush's material when its three corners are inside the swept
// tool, its normal faces the contact force (F·n > 0), and it is reached from a
// contact leaf through leaves that pass both tests, so paint never jumps
// through a thin wall or across a gap.
#pragma once

#include <span>
#include <vector>

#include "shotpaint/geometry/paint/subdivision_forest.h"
#include "shotpaint/geometry/primitive_distance.h"

namespace shotpaint {

struct ToolSweep {
  Capsule tool;           // the sphere swept from the previous sample to this one
  Vec3 force_start;       // unit force direction at tool.start
  Vec3 force_end;         // unit force direction at tool.end
  Material material = 0;  // 0 erases
};

struct PaintResult {
  std::size_t painted_leaves = 0;  // leaves inside the rule, whether or not they changed
  std::size_t changed_leaves = 0;  // leaves whose material changed
};

// Working memory reused between calls (one per painter), so a sample
// allocates nothing once it has warmed up.
struct PaintScratch {
  std::vector<std::uint8_t> seen;  // per node id
  std::vector<NodeId> visited;
  std::vector<NodeId> queue;
};

// Floods from `seeds` (the leaves holding the contact points) across shared
// edges through leaves that pass the rule, and paints them. Every painted
// leaf lies inside sweep.tool, so the flood never leaves it. Seeds that fail
// the rule paint nothing.
PaintResult paint_sweep(SubdivisionForest& forest, const ToolSweep& sweep,
                        std::span<const NodeId> seeds, PaintScratch& scratch);

}  // namespace shotpaint
