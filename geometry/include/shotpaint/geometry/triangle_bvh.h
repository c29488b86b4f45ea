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

class TriangleBvh {
 public:
  explicit TriangleBvh(const TriangleMesh& mesh);

  // The closest point of the surface to p, among points closer than max_distance.
  SurfaceHit closest_point(const Vec3& p,
                           double max_distance = std::numeric_limits<double>::infinity()) const;
  // Appends to `out` every triangle whose bounding box overlaps `box`.
  void overlapping(const Box3& box, std::vector<std::uint32_t>& out) const;
  // Appends every triangle that may meet `region` (Capsule::may_meet_triangle,
  // so a superset of those that do), except triangles lying wholly inside
  // `skip_inside` when given: a brush that moved a little only needs what its
  // region newly reaches.
  void meeting(const Capsule& region, std::vector<std::uint32_t>& out,
               const Capsule* skip_inside = nullptr) const;
  std::size_t memory_bytes() const;
  // The mesh it was built over (SurfaceHit::triangle indexes its triangles).
  const TriangleMesh& mesh() const { return mesh_; }

 private:
  struct Node {
    Box3 box;
    std::uint32_t first;  // leaf: first index into order_; inner: right child (left is next)
    std::uint32_t count;  // leaf: triangle count; inner: 0
  };
  // Appends the triangles that pass keep_triangle(a, b, c) under nodes whose
  // boxes pass keep_node(box): the one traversal behind both box queries.
  template <class NodeTest, class TriangleTest>
  void collect(const NodeTest& keep_node, const TriangleTest& keep_triangle,
               std::vector<std::uint32_t>& out) const;
  std::uint32_t build(std::uint32_t begin, std::uint32_t end, std::vector<Vec3>& centroids);
  const TriangleMesh& mesh_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;
};

}  // namespace shotpaint
