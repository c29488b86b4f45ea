#include "shotpaint/geometry/boundary/corner_filter.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

constexpr double kRadiansToDegrees = 180.0 / 3.14159265358979323846;

// Interior angle of leaf `n` at corner i, or nullopt when an edge there has no
// length (the angle would mean nothing, and atan2 would call it 0, i.e. sharp).
std::optional<double> corner_angle_degrees(const SubdivisionForest& forest, const ForestNode& n,
                                           int i) {
  const Vec3& apex = forest.position(n.v[i]);
  const Vec3 to_next = forest.position(n.v[(i + 1) % 3]) - apex;
  const Vec3 to_prev = forest.position(n.v[(i + 2) % 3]) - apex;
  if (to_next.squaredNorm() == 0.0 || to_prev.squaredNorm() == 0.0) return std::nullopt;
  // atan2 of |cross| and dot stays accurate for nearly flat and nearly closed corners.
  return std::atan2(to_next.cross(to_prev).norm(), to_next.dot(to_prev)) * kRadiansToDegrees;
}

// The material leaf `id` should take because one of its tips is sharper than
// the threshold, or nullopt. Cheap for the common case: most leaves have fewer
// than two edges on the boundary and return before any geometry is computed.
std::optional<Material> sharp_tip_material(const SubdivisionForest& forest, NodeId id,
                                           double threshold_degrees) {
  const ForestNode& n = forest.node(id);
  constexpr int kSame = -1;  // same material, mesh border or non-manifold edge
  int across[3];
  int boundary_edges = 0;
  for (int j = 0; j < 3; ++j) {
    across[j] = kSame;
    if (n.neighbor[j] == kNone) continue;
    const Material m = forest.node(n.neighbor[j]).material;
    if (m == n.material) continue;
    across[j] = m;
    ++boundary_edges;
  }
  if (boundary_edges < 2) return std::nullopt;

  std::optional<Material> result;
  double sharpest = threshold_degrees;
  for (int i = 0; i < 3; ++i) {
    // Edges (i+2)%3 and i are the two that meet at v[i].
    const int before = across[(i + 2) % 3], after = across[i];
    if (before == kSame || before != after) continue;  // a junction of materials is no tip
    const std::optional<double> angle = corner_angle_degrees(forest, n, i);
    // Strictly sharper keeps the lowest corner on ties, so the choice is deterministic.
    if (angle && *angle < sharpest) {
      sharpest = *angle;
      result = static_cast<Material>(after);
    }
  }
  return result;
}

void validate(const CornerFilterOptions& options) {
  const double t = options.threshold_degrees;
  if (!(t > 0.0 && t <= 180.0)) {  // also rejects NaN
    throw InvalidInputError("corner filter: threshold_degrees must be in (0, 180], got " +
                            std::to_string(t));
  }
  if (options.max_passes == 0) {
    throw InvalidInputError("corner filter: max_passes must be at least 1");
  }
}

}  // namespace

CornerFilterResult filter_sharp_corners(SubdivisionForest& forest,
                                        const CornerFilterOptions& options) {
  validate(options);
  CornerFilterResult result;

  // Node ids never change under set_material, so the work lists can hold ids.
  // Visiting them in increasing order, and applying each edit at once (later
  // leaves of the same pass see it), keeps the outcome deterministic; applying
  // a whole pass at once instead could flip two facing tips into each other.
  std::vector<NodeId> work;
  work.reserve(forest.leaf_count());
  for (NodeId id = 0; id < forest.node_capacity(); ++id) {
    const ForestNode& n = forest.node(id);
    if (n.alive && n.is_leaf()) work.push_back(id);
  }

  std::vector<NodeId> next;
  while (!work.empty() && result.passes < options.max_passes) {
    ++result.passes;
    next.clear();
    for (const NodeId id : work) {
      const std::optional<Material> material =
          sharp_tip_material(forest, id, options.threshold_degrees);
      if (!material) continue;
      const Material old = forest.node(id).material;
      forest.set_material(id, *material);
      ++(old == 0 ? result.filled : result.reverted);
      // Only a leaf whose edge neighbour changed can have become a tip.
      for (const NodeId neighbor : forest.node(id).neighbor) {
        if (neighbor != kNone) next.push_back(neighbor);
      }
    }
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    work.swap(next);
  }
  return result;
}

}  // namespace shotpaint
