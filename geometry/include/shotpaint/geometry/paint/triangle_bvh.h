// Bounding-volume hierarchy over a mesh's triangles: closest-point queries
// (is a brush in contact, which triangle does it touch) and box overlap
// queries (which triangles can a capsule reach). Built once; the mesh it was
// built from must not move.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "shotpaint/geometry/primitive_distance.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

struct SurfaceHit {
  std::uint32_t triangle = 0xFFFFFFFFu;  // 0xFFFFFFFF when nothing was within reach
  Vec3 point = Vec3::Zero();
  Vec3 barycentric = Vec3::Zero();
  double distance = std::numeric_limits<double>::infinity();
  bool found() const { return triangle != 0xFFFFFFFFu; }
};

struct BvhQueryStats {
  std::size_t nodes_opened = 0;      // nodes whose bound was nearer than the best so far
  std::size_t triangles_tested = 0;  // exact point-triangle distances computed
};

struct BvhOptions {
  // Also bound every node by a box turned to its triangles' mean normal,
  // which is thin over a nearly flat patch. A closest-point query from a
  // point a tool radius off the surface then opens the few nodes near the
  // contact, where axis-aligned boxes alone open every node that pokes into
  // the query ball (a number growing with the triangle density). Costs 64
  // bytes per node and a pass over each node's triangles at build; the haptic renderer uses it.
  bool oriented_bounds = false;
};

class TriangleBvh {
 public:
  explicit TriangleBvh(const TriangleMesh& mesh, const BvhOptions& options = {});

  // The closest point of the surface to p, among points closer than
  // max_distance. `stats`, when given, receives what the query looked at.
  SurfaceHit closest_point(const Vec3& p,
                           double max_distance = std::numeric_limits<double>::infinity(),
                           BvhQueryStats* stats = nullptr) const;
  // Appends to `out` every triangle whose bounding box overlaps `box`.
  void overlapping(const Box3& box, std::vector<std::uint32_t>& out) const;
  // Appends every triangle that may meet `region` (Capsule::may_meet_triangle,
  // so a superset of those that do), except triangles lying wholly inside
  // `skip_inside` when given: a brush that moved a little only needs what its
  // region newly reaches.
  void meeting(const Capsule& region, std::vector<std::uint32_t>& out,
               const Capsule* skip_inside = nullptr) const;
  std::size_t memory_bytes() const;
  bool has_oriented_bounds() const { return !oriented_.empty(); }
  // The mesh it was built over (SurfaceHit::triangle indexes its triangles).
  const TriangleMesh& mesh() const { return mesh_; }

 private:
  struct Node {
    Box3 box;
    std::uint32_t first;  // leaf: first index into order_; inner: right child (left is next)
    std::uint32_t count;  // leaf: triangle count; inner: 0
  };
  // A node's extent along an orthonormal frame whose first axis is its
  // triangles' mean normal (floats; extents rounded outward).
  struct alignas(64) OrientedBound {
    float axes[3][3];
    float lo[3], hi[3];
    std::uint32_t flat;  // thin enough along the normal to be worth testing
  };
  // A lower bound of the distance from p to the node's triangles, squared;
  // the oriented bound is only worked out when the aligned one is below `best`.
  double node_distance_squared(std::uint32_t index, const Vec3& p, double best) const;
  void bound_oriented(std::uint32_t index, std::uint32_t begin, std::uint32_t end);
  // Appends the triangles that pass keep_triangle(a, b, c) under nodes whose
  // boxes pass keep_node(box): the one traversal behind both box queries.
  template <class NodeTest, class TriangleTest>
  void collect(const NodeTest& keep_node, const TriangleTest& keep_triangle,
               std::vector<std::uint32_t>& out) const;
  const TriangleMesh& mesh_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;
  std::vector<OrientedBound> oriented_;  // empty unless BvhOptions::oriented_bounds
};

}  // namespace shotpaint
