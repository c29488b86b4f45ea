#include "skin_tool.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "halfedges.h"

namespace shotpaint {
namespace {

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

// The leaf vertex ids of a base triangle's corners, counter-clockwise seen
// from outside: the extreme points of the vertices of the leaves tiling it.
std::optional<Tri> base_corners(const TriangleMesh& mesh,
                                const std::vector<std::uint32_t>& leaves) {
  std::vector<std::uint32_t> vertices;
  Vec3 mean = Vec3::Zero(), normal = Vec3::Zero();
  for (std::uint32_t t : leaves) {
    const Tri& tri = mesh.triangles[t];
    vertices.insert(vertices.end(), tri.begin(), tri.end());
    normal += (mesh.positions[tri[1]] - mesh.positions[tri[0]])
                  .cross(mesh.positions[tri[2]] - mesh.positions[tri[0]]);
  }
  for (std::uint32_t v : vertices) mean += mesh.positions[v];
  mean /= static_cast<double>(vertices.size());
  auto farthest = [&](auto&& measure) {
    return *std::max_element(
        vertices.begin(), vertices.end(),
        [&](std::uint32_t x, std::uint32_t y) { return measure(x) < measure(y); });
  };
  const auto& p = mesh.positions;
  const std::uint32_t a = farthest([&](std::uint32_t v) { return (p[v] - mean).squaredNorm(); });
  const std::uint32_t b = farthest([&](std::uint32_t v) { return (p[v] - p[a]).squaredNorm(); });
  const std::uint32_t c =
      farthest([&](std::uint32_t v) { return (p[v] - p[a]).cross(p[b] - p[a]).squaredNorm(); });
  const Vec3 n = (p[b] - p[a]).cross(p[c] - p[a]);
  if (n.squaredNorm() == 0.0) return std::nullopt;
  return n.dot(normal) >= 0.0 ? Tri{a, b, c} : Tri{a, c, b};
}

// For each vertex of `triangles`, a displacement moving the surface there a
// unit distance inward. `mitred`: the least-squares fit to its own triangles'
// planes (sum over them of w (n . d - 1)^2, n the unit normal, w the corner
// angle): the normal on a flat region, the mitre at a crease or corner, so
// the faces on either side keep their distance; a little Tikhonov pull
// towards their mean normal settles what the normals leave free. Otherwise the
// mean normal of the surface within `radius` (reached across it, weights
// falling to zero there): smoother where a fine mesh bends sharply (a mitre
// jumps from the crease's vertices to their neighbours) but thinner across a
// crease.
std::vector<Vec3> unit_offsets(const TriangleMesh& mesh,
                               const std::vector<std::uint32_t>& triangles, double radius,
                               bool mitred) {
  const std::size_t n = mesh.positions.size();
  // Triangles around each vertex, compressed.
  std::vector<std::uint32_t> start(n + 1, 0), around(mesh.triangles.size() * 3);
  for (const Tri& t : mesh.triangles)
    for (std::uint32_t v : t) ++start[v + 1];
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t i = 0; i < mesh.triangles.size(); ++i)
    for (std::uint32_t v : mesh.triangles[i]) around[fill[v]++] = i;
  std::vector<Vec3> unit_normal(mesh.triangles.size()), centre(mesh.triangles.size());
  std::vector<double> area(mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Tri& t = mesh.triangles[i];
    const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    const Vec3 cross = (b - a).cross(c - a);
    area[i] = 0.5 * cross.norm();
    unit_normal[i] = area[i] > 0.0 ? Vec3(cross.normalized()) : Vec3::Zero();
    centre[i] = (a + b + c) / 3.0;
  }

  // A fine mesh could make the neighbourhood huge; this many triangles
  // already average the surface well.
  constexpr std::size_t kMaxNeighbourhood = 4096;
  constexpr double kPull = 1e-6;
  std::vector<Vec3> offsets(n, Vec3::Zero());
  std::vector<std::uint32_t> stamp(mesh.triangles.size(), 0xFFFFFFFFu), queue;
  std::vector<bool> done(n, false);
  for (std::uint32_t seed : triangles) {
    for (std::uint32_t v : mesh.triangles[seed]) {
      if (done[v]) continue;
      done[v] = true;
      const Vec3& p = mesh.positions[v];
      Eigen::Matrix3d star_matrix = Eigen::Matrix3d::Zero();
      Vec3 normal_sum = Vec3::Zero(), star_sum = Vec3::Zero();
      double weight_sum = 0.0, star_weight = 0.0;
      queue.clear();
      for (std::uint32_t k = start[v]; k < start[v + 1]; ++k) {
        stamp[around[k]] = v;
        queue.push_back(around[k]);
      }
      const std::size_t incident = queue.size();
      for (std::size_t q = 0; q < queue.size(); ++q) {
        const std::uint32_t t = queue[q];
        double weight = 0.0;
        if (q < incident) {
          // Its own triangles count with the part of them within the radius.
          const Tri& tri = mesh.triangles[t];
          const int j = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
          const Vec3 e1 = mesh.positions[tri[(j + 1) % 3]] - p,
                     e2 = mesh.positions[tri[(j + 2) % 3]] - p;
          const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
          weight = std::min(area[t], 0.5 * angle * radius * radius);
          star_matrix += angle * unit_normal[t] * unit_normal[t].transpose();
          star_sum += angle * unit_normal[t];
          star_weight += angle;
        } else {
          const double d2 = (centre[t] - p).squaredNorm() / (radius * radius);
          if (d2 >= 1.0) continue;  // too far: counts nothing, spreads no further
          weight = (1.0 - d2) * area[t];
        }
        normal_sum += weight * unit_normal[t];
        weight_sum += weight;
        if (queue.size() >= kMaxNeighbourhood) continue;
        for (std::uint32_t w : mesh.triangles[t])
          for (std::uint32_t k = start[w]; k < start[w + 1]; ++k)
            if (stamp[around[k]] != v) {
              stamp[around[k]] = v;
              queue.push_back(around[k]);
            }
      }
      if (!(weight_sum > 0.0) || normal_sum.norm() == 0.0) continue;
      const Vec3 mean = normal_sum.normalized();
      if (!mitred || star_sum.norm() == 0.0) {
        offsets[v] = mean;
        continue;
      }
      // Pulled towards its own mean normal: on a flat star the free
      // directions stay still.
      const double pull = kPull * star_weight;
      offsets[v] = (star_matrix + pull * Eigen::Matrix3d::Identity())
                       .ldlt()
                       .solve(star_sum + pull * star_sum.normalized());
    }
  }
  return offsets;
}

}  // namespace

std::vector<Vec3> skin_offsets(const TriangleMesh& mesh, const std::vector<std::uint32_t>& base_of,
                               const std::vector<std::uint32_t>& triangles, double radius,
                               bool mitred) {
  const bool has_bases = base_of.size() == mesh.triangles.size();
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> leaves_of_base;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t)
    leaves_of_base[has_bases ? base_of[t] : t].push_back(t);
  // The base mesh over the same vertex ids: corners are leaf vertices.
  TriangleMesh base;
  base.positions = mesh.positions;
  std::unordered_map<std::uint32_t, std::uint32_t> base_index;
  for (const auto& [id, leaves] : leaves_of_base) {
    if (const auto corners = base_corners(mesh, leaves)) {
      base_index[id] = static_cast<std::uint32_t>(base.triangles.size());
      base.triangles.push_back(*corners);
    }
  }
  std::vector<std::uint32_t> all(base.triangles.size());
  std::iota(all.begin(), all.end(), 0u);
  const std::vector<Vec3> base_offsets = unit_offsets(base, all, radius, mitred);

  // Interpolated linearly across each (flat) base triangle and not
  // normalised, the offset is affine there: the slivers a repaint leaves
  // inside a base triangle keep their orientation when moved.
  std::vector<Vec3> directions(mesh.positions.size(), Vec3::Zero());
  std::vector<bool> done(mesh.positions.size(), false);
  for (std::uint32_t t : triangles) {
    const auto found = base_index.find(has_bases ? base_of[t] : t);
    for (std::uint32_t v : mesh.triangles[t]) {
      if (done[v]) continue;
      done[v] = true;
      const Vec3& p = mesh.positions[v];
      if (found == base_index.end()) {
        const Tri& tri = mesh.triangles[t];
        directions[v] = (mesh.positions[tri[1]] - mesh.positions[tri[0]])
                            .cross(mesh.positions[tri[2]] - mesh.positions[tri[0]])
                            .normalized();
        continue;
      }
      const Tri& c = base.triangles[found->second];
      const Vec3 &a = mesh.positions[c[0]], &b = mesh.positions[c[1]], &d = mesh.positions[c[2]];
      const Vec3 n = (b - a).cross(d - a);
      Vec3 weights((b - p).cross(d - p).dot(n), (d - p).cross(a - p).dot(n),
                   (a - p).cross(b - p).dot(n));
      weights = weights.cwiseMax(0.0);
      weights /= weights.sum();
      directions[v] = weights[0] * base_offsets[c[0]] + weights[1] * base_offsets[c[1]] +
                      weights[2] * base_offsets[c[2]];
    }
  }
  return directions;
}

std::vector<std::vector<std::uint32_t>> patch_components(
    const TriangleMesh& mesh, const std::vector<std::uint32_t>& triangles) {
  std::vector<std::uint32_t> parent(triangles.size());
  std::iota(parent.begin(), parent.end(), 0u);
  // A triangle meets its neighbour across an edge on the reversed halfedge.
  std::unordered_map<std::uint64_t, std::uint32_t> by_halfedge;
  by_halfedge.reserve(triangles.size() * 3);
  for (std::uint32_t i = 0; i < triangles.size(); ++i) {
    const Tri& t = mesh.triangles[triangles[i]];
    for (int j = 0; j < 3; ++j) by_halfedge[directed_key(t[j], t[(j + 1) % 3])] = i;
  }
  for (std::uint32_t i = 0; i < triangles.size(); ++i) {
    const Tri& t = mesh.triangles[triangles[i]];
    for (int j = 0; j < 3; ++j) {
      const auto other = by_halfedge.find(directed_key(t[(j + 1) % 3], t[j]));
      if (other != by_halfedge.end())
        parent[find_root(parent, i)] = find_root(parent, other->second);
    }
  }
  std::unordered_map<std::uint32_t, std::size_t> index_of_root;
  std::vector<std::vector<std::uint32_t>> patches;
  std::vector<std::uint32_t> order(triangles.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return triangles[a] < triangles[b]; });
  for (std::uint32_t i : order) {
    const std::uint32_t root = find_root(parent, i);
    const auto [it, inserted] = index_of_root.emplace(root, patches.size());
    if (inserted) patches.emplace_back();
    patches[it->second].push_back(triangles[i]);
  }
  return patches;
}

TriangleMesh build_skin_tool(const TriangleMesh& part, const std::vector<Vec3>& directions,
                             const std::vector<std::uint32_t>& triangles, double inward,
                             double outward) {
  std::unordered_set<std::uint64_t> patch_halfedges;
  patch_halfedges.reserve(triangles.size() * 3);
  for (std::uint32_t t : triangles) {
    const Tri& tri = part.triangles[t];
    for (int j = 0; j < 3; ++j) patch_halfedges.insert(directed_key(tri[j], tri[(j + 1) % 3]));
  }

  TriangleMesh tool;
  // Per part vertex: its outer copy, inner copy and (border only) the vertex
  // itself, so the walls pass through the painted border exactly.
  struct Copies {
    std::uint32_t outer = 0, inner = 0, surface = 0;
    bool has_surface = false;
  };
  std::unordered_map<std::uint32_t, Copies> copies;
  auto copies_of = [&](std::uint32_t v) -> Copies& {
    const auto [it, inserted] = copies.try_emplace(v);
    if (inserted) {
      it->second.outer = static_cast<std::uint32_t>(tool.positions.size());
      tool.positions.push_back(part.positions[v] + outward * directions[v]);
      it->second.inner = static_cast<std::uint32_t>(tool.positions.size());
      tool.positions.push_back(part.positions[v] - inward * directions[v]);
    }
    return it->second;
  };
  auto surface_of = [&](std::uint32_t v) {
    Copies& c = copies_of(v);
    if (!c.has_surface) {
      c.surface = static_cast<std::uint32_t>(tool.positions.size());
      tool.positions.push_back(part.positions[v]);
      c.has_surface = true;
    }
    return c.surface;
  };

  for (std::uint32_t t : triangles) {
    const Tri& tri = part.triangles[t];
    tool.triangles.push_back(
        {copies_of(tri[0]).outer, copies_of(tri[1]).outer, copies_of(tri[2]).outer});
    tool.triangles.push_back(
        {copies_of(tri[2]).inner, copies_of(tri[1]).inner, copies_of(tri[0]).inner});
  }
  for (std::uint32_t t : triangles) {
    const Tri& tri = part.triangles[t];
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t a = tri[j], b = tri[(j + 1) % 3];
      if (patch_halfedges.count(directed_key(b, a)) != 0) continue;  // inside the patch
      const std::uint32_t sa = surface_of(a), sb = surface_of(b);
      const Copies& ca = copies.at(a);
      const Copies& cb = copies.at(b);
      // Each band's diagonal joins the lower-numbered vertex's offset copy to
      // the other's surface vertex: the neighbouring patch, walking the
      // border the other way, picks the same diagonal.
      if (a < b) {
        tool.triangles.push_back({cb.outer, ca.outer, sb});
        tool.triangles.push_back({ca.outer, sa, sb});
        tool.triangles.push_back({sb, sa, ca.inner});
        tool.triangles.push_back({sb, ca.inner, cb.inner});
      } else {
        tool.triangles.push_back({cb.outer, ca.outer, sa});
        tool.triangles.push_back({cb.outer, sa, sb});
        tool.triangles.push_back({sb, sa, cb.inner});
        tool.triangles.push_back({sa, ca.inner, cb.inner});
      }
    }
  }
  return tool;
}

}  // namespace shotpaint
