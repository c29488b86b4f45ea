#include "shotpaint/geometry/paint/triangle_bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "shotpaint/geometry/paint/median_split_tree.h"
#include "shotpaint/geometry/primitive_distance.h"

namespace shotpaint {
namespace {

constexpr std::uint32_t kLeafSize = 4;

double box_distance_squared(const Box3& box, const Vec3& p) {
  const Vec3 d = (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0);
  return d.squaredNorm();
}

// An orthonormal frame whose first axis is the unit vector n, without
// branches (Duff et al. 2017, "Building an Orthonormal Basis, Revisited").
void frame_of(const Vec3& n, Vec3 axes[3]) {
  const double sign = std::copysign(1.0, n.z());
  const double a = -1.0 / (sign + n.z());
  const double b = n.x() * n.y() * a;
  axes[0] = n;
  axes[1] = Vec3(1.0 + sign * n.x() * n.x() * a, sign * b, -sign * n.x());
  axes[2] = Vec3(b, sign + n.y() * n.y() * a, -n.y());
}

float round_down(double x) {
  float f = static_cast<float>(x);
  return double(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
float round_up(double x) {
  float f = static_cast<float>(x);
  return double(f) < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

bool boxes_overlap(const Box3& a, const Box3& b) {
  return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

}  // namespace

TriangleBvh::TriangleBvh(const TriangleMesh& mesh, const BvhOptions& options) : mesh_(mesh) {
  const auto n = static_cast<std::uint32_t>(mesh.triangles.size());
  order_.resize(n);
  std::vector<Vec3> centroids(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    order_[t] = t;
    const Tri& tri = mesh.triangles[t];
    centroids[t] = (mesh.positions[tri[0]] + mesh.positions[tri[1]] + mesh.positions[tri[2]]) / 3.0;
  }
  nodes_.reserve(2 * (n / kLeafSize + 1));
  if (n == 0) return;
  const bool oriented = options.oriented_bounds;
  build_median_split(
      nodes_, order_, 0, n, kLeafSize, [&](std::uint32_t t) -> const Vec3& { return centroids[t]; },
      [&](Box3& box, std::uint32_t t) {
        for (std::uint32_t v : mesh.triangles[t]) box.extend(mesh.positions[v]);
      },
      [&](std::uint32_t index, std::uint32_t begin, std::uint32_t end) {
        if (!oriented) return;
        if (oriented_.size() <= index) oriented_.resize(index + 1);
        bound_oriented(index, begin, end);
      });
}

void TriangleBvh::bound_oriented(std::uint32_t index, std::uint32_t begin, std::uint32_t end) {
  Vec3 sum = Vec3::Zero();  // twice the area-weighted normal
  for (std::uint32_t i = begin; i < end; ++i) {
    const Tri& t = mesh_.triangles[order_[i]];
    sum += (mesh_.positions[t[1]] - mesh_.positions[t[0]])
               .cross(mesh_.positions[t[2]] - mesh_.positions[t[0]]);
  }
  const double length = sum.norm();
  const Vec3 n = length > 0.0 && std::isfinite(length) ? Vec3(sum / length) : Vec3::UnitZ();
  OrientedBound& o = oriented_[index];
  Vec3 exact[3];
  frame_of(n, exact);
  // The query uses the axes as stored (float), so the extents are taken along those.
  Vec3 axes[3];
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 3; ++j) o.axes[k][j] = static_cast<float>(exact[k][j]);
    axes[k] = Vec3(o.axes[k][0], o.axes[k][1], o.axes[k][2]);
  }
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::uint32_t i = begin; i < end; ++i) {
    for (std::uint32_t v : mesh_.triangles[order_[i]]) {
      const Vec3& q = mesh_.positions[v];
      const Vec3 u(axes[0].dot(q), axes[1].dot(q), axes[2].dot(q));
      lo = lo.cwiseMin(u);
      hi = hi.cwiseMax(u);
    }
  }
  for (int k = 0; k < 3; ++k) {
    o.lo[k] = round_down(lo[k]);
    o.hi[k] = round_up(hi[k]);
  }
  // Only a node much thinner along its normal than its aligned box is across
  // can prune what that box does not; the others skip the extra test.
  const Vec3 sides = nodes_[index].box.max - nodes_[index].box.min;
  o.flat = (hi[0] - lo[0]) < 0.25 * sides.minCoeff() ? 1u : 0u;
}

double TriangleBvh::node_distance_squared(std::uint32_t index, const Vec3& p, double best) const {
  const double aligned = box_distance_squared(nodes_[index].box, p);
  // The turned box costs a frame; a node the aligned one prunes skips it.
  if (oriented_.empty() || aligned >= best) return aligned;
  const OrientedBound& o = oriented_[index];
  if (!o.flat) return aligned;
  double turned = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double u =
        double(o.axes[k][0]) * p.x() + double(o.axes[k][1]) * p.y() + double(o.axes[k][2]) * p.z();
    const double d = std::max({0.0, double(o.lo[k]) - u, u - double(o.hi[k])});
    turned += d * d;
  }
  // Both are lower bounds of the distance to the node's triangles, squared.
  // The float axes are orthonormal to about 1e-7, which can stretch
  // distances measured along them by as much; the margin covers that.
  return std::max(aligned, turned * (1.0 - 1e-6));
}

SurfaceHit TriangleBvh::closest_point(const Vec3& p, double max_distance,
                                      BvhQueryStats* stats) const {
  SurfaceHit hit;
  if (nodes_.empty()) return hit;
  double best = max_distance * max_distance;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  double distance_of[128];  // the bound each stacked node was pushed with
  distance_of[0] = node_distance_squared(0, p, best);
  while (top > 0) {
    --top;
    const Node& node = nodes_[stack[top]];
    if (distance_of[top] >= best) continue;
    if (stats) ++stats->nodes_opened;
    if (node.count > 0) {
      if (stats) stats->triangles_tested += node.count;
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const std::uint32_t t = order_[i];
        const Tri& tri = mesh_.triangles[t];
        const TrianglePoint q = closest_point_on_triangle(
            p, mesh_.positions[tri[0]], mesh_.positions[tri[1]], mesh_.positions[tri[2]]);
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
    const double dl = node_distance_squared(left, p, best);
    const double dr = node_distance_squared(right, p, best);
    if (top + 2 > 128) continue;  // cannot happen for a median-split tree under 2^64 triangles
    const bool left_first = dl < dr;
    stack[top] = left_first ? right : left;
    distance_of[top++] = left_first ? dr : dl;
    stack[top] = left_first ? left : right;
    distance_of[top++] = left_first ? dl : dr;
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
  return nodes_.capacity() * sizeof(Node) + order_.capacity() * sizeof(std::uint32_t) +
         oriented_.capacity() * sizeof(OrientedBound);
}

}  // namespace shotpaint
