#include "shotpaint/geometry/triangle_bvh.h"

#include <algorithm>
#include <cmath>

#include "shotpaint/geometry/primitive_distance.h"

namespace shotpaint {
namespace {

constexpr std::uint32_t kLeafSize = 4;

double box_distance_squared(const Box3& box, const Vec3& p) {
  const Vec3 d = (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0);
  return d.squaredNorm();
}

bool boxes_overlap(const Box3& a, const Box3& b) {
  return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

}  // namespace

TriangleBvh::TriangleBvh(const TriangleMesh& mesh) : mesh_(mesh) {
  const auto n = static_cast<std::uint32_t>(mesh.triangles.size());
  order_.resize(n);
  std::vector<Vec3> centroids(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    order_[t] = t;
    const Tri& tri = mesh.triangles[t];
    centroids[t] = (mesh.positions[tri[0]] + mesh.positions[tri[1]] + mesh.positions[tri[2]]) / 3.0;
  }
  nodes_.reserve(2 * (n / kLeafSize + 1));
  if (n > 0) build(0, n, centroids);
}

std::uint32_t TriangleBvh::build(std::uint32_t begin, std::uint32_t end,
                                 std::vector<Vec3>& centroids) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back(Node{});
  Box3 box, centre_box;
  for (std::uint32_t i = begin; i < end; ++i) {
    const Tri& tri = mesh_.triangles[order_[i]];
    for (std::uint32_t v : tri) box.extend(mesh_.positions[v]);
    centre_box.extend(centroids[order_[i]]);
  }
  nodes_[index].box = box;
  if (end - begin <= kLeafSize) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  int axis = 0;
  const Vec3 extent = centre_box.max - centre_box.min;
  if (extent.y() > extent[axis]) axis = 1;
  if (extent.z() > extent[axis]) axis = 2;
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](std::uint32_t a, std::uint32_t b) {
                     return centroids[a][axis] < centroids[b][axis];
                   });
  build(begin, mid, centroids);
  const std::uint32_t right = build(mid, end, centroids);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  return index;
}

SurfaceHit TriangleBvh::closest_point(const Vec3& p, double max_distance) const {
  SurfaceHit hit;
  if (nodes_.empty()) return hit;
  double best = max_distance * max_distance;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (box_distance_squared(node.box, p) >= best) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const std::uint32_t t = order_[i];
        const Tri& tri = mesh_.triangles[t];
        const TrianglePoint q = closest_point_on_triangle(p, mesh_.positions[tri[0]],
                                                          mesh_.positions[tri[1]],
                                                          mesh_.positions[tri[2]]);
        if (q.distance_squared < best) {
          best = q.distance_squared;
          hit.triangle = t;
          hit.point = q.point;
          hit.barycentric = q.barycentric;
        }
      }
      continue;
    }
    // Visit the nearer child first so the bound shrinks early.
    const std::uint32_t left = static_cast<std::uint32_t>(&node - nodes_.data()) + 1;
    const std::uint32_t right = node.first;
    const double dl = box_distance_squared(nodes_[left].box, p);
    const double dr = box_distance_squared(nodes_[right].box, p);
    if (top + 2 > 128) continue;  // cannot happen for a median-split tree under 2^64 triangles
    if (dl < dr) {
      stack[top++] = right;
      stack[top++] = left;
    } else {
      stack[top++] = left;
      stack[top++] = right;
    }
  }
  if (hit.found()) hit.distance = std::sqrt(best);
  return hit;
}

namespace {

// All eight corners inside a convex region means the whole box is.
bool box_inside(const Box3& b, const Capsule& c) {
  if ((b.max - b.min).squaredNorm() > 4.0 * c.radius * c.radius) return false;
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner((k & 1) ? b.max.x() : b.min.x(), (k & 2) ? b.max.y() : b.min.y(),
                      (k & 4) ? b.max.z() : b.min.z());
    if (!c.contains(corner)) return false;
  }
  return true;
}

}  // namespace

template <class NodeTest, class TriangleTest>
void TriangleBvh::collect(const NodeTest& keep_node, const TriangleTest& keep_triangle,
                          std::vector<std::uint32_t>& out) const {
  if (nodes_.empty()) return;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t index = stack[--top];
    const Node& node = nodes_[index];
    if (!keep_node(node.box)) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const Tri& t = mesh_.triangles[order_[i]];
        if (keep_triangle(mesh_.positions[t[0]], mesh_.positions[t[1]], mesh_.positions[t[2]])) {
          out.push_back(order_[i]);
        }
      }
      continue;
    }
    stack[top++] = node.first;
    stack[top++] = index + 1;
  }
}

void TriangleBvh::overlapping(const Box3& box, std::vector<std::uint32_t>& out) const {
  collect([&](const Box3& node) { return boxes_overlap(node, box); },
          [&](const Vec3& a, const Vec3& b, const Vec3& c) {
            Box3 tri_box;
            tri_box.extend(a);
            tri_box.extend(b);
            tri_box.extend(c);
            return boxes_overlap(tri_box, box);
          },
          out);
}

void TriangleBvh::meeting(const Capsule& region, std::vector<std::uint32_t>& out,
                          const Capsule* skip_inside) const {
  // Boxes are pruned against the capsule's bounding sphere (cheap and
  // conservative for the short segments a stroke sample sweeps), triangles
  // with the capsule's own conservative test.
  const Vec3 centre = 0.5 * (region.start + region.end);
  const double reach = region.radius + 0.5 * (region.end - region.start).norm();
  collect(
      [&](const Box3& node) {
        const Vec3 nearest = centre.cwiseMax(node.min).cwiseMin(node.max);
        if ((nearest - centre).squaredNorm() > reach * reach) return false;
        return !(skip_inside && box_inside(node, *skip_inside));
      },
      [&](const Vec3& a, const Vec3& b, const Vec3& c) {
        if (!region.may_meet_triangle(a, b, c)) return false;
        return !(skip_inside && skip_inside->contains(a) && skip_inside->contains(b) &&
                 skip_inside->contains(c));
      },
      out);
}

std::size_t TriangleBvh::memory_bytes() const {
  return nodes_.capacity() * sizeof(Node) + order_.capacity() * sizeof(std::uint32_t);
}

}  // namespace shotpaint
