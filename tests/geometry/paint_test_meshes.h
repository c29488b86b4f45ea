// Small meshes built in code for the painting tests, and checks on a forest
// that every painting test wants (conformity, closedness, neighbour links).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

#include "shotpaint/geometry/paint/leaf_mesh.h"
#include "shotpaint/geometry/paint/stroke.h"
#include "shotpaint/geometry/paint/subdivision_forest.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint::test {

// n x n squares of side `size / n` in the z = 0 plane, normals +z.
inline TriangleMesh flat_grid(int n, double size) {
  TriangleMesh m;
  const double h = size / n;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.emplace_back(i * h, j * h, 0.0);
  auto id = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

// Open cylinder of radius 1 around the z axis, outward facing: `around`
// columns, rows dz apart that climb `twist` rows per turn (0: flat rings).
inline TriangleMesh helical_cylinder(int around, int rows, int twist, double dz) {
  TriangleMesh m;
  for (int j = 0; j <= rows + twist; ++j) {
    for (int i = 0; i < around; ++i) {
      const double a = 2.0 * M_PI * i / around;
      m.positions.emplace_back(std::cos(a), std::sin(a),
                               -0.5 * rows * dz + dz * (j + double(twist) * i / around));
    }
  }
  // Column `around` is column 0 of the row `twist` higher.
  auto id = [&](int i, int j) {
    return static_cast<std::uint32_t>((j + (i / around) * twist) * around + (i % around));
  };
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < around; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

// One triangle with edges of roughly `edge` in the z = 0 plane, facing +z.
inline TriangleMesh single_triangle(double edge) {
  TriangleMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(edge, 0, 0), Vec3(0.45 * edge, 0.85 * edge, 0)};
  m.triangles = {{0, 1, 2}};
  return m;
}

// Closed axis-aligned box [lo, hi], outward oriented, 12 triangles.
inline TriangleMesh box(const Vec3& lo, const Vec3& hi) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k) {
    m.positions.emplace_back((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                             (k & 4) ? hi.z() : lo.z());
  }
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

// Closed prism of `n` sides round the z axis, radius r, from z = 0 to h, as
// CAD tessellators mesh a cylinder: each end a fan of slivers from one rim
// vertex (no vertex inside it), each side one tall quad in two triangles.
inline TriangleMesh cad_like_cylinder(int n, double r, double h) {
  TriangleMesh m;
  for (int z = 0; z < 2; ++z) {
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * M_PI * k / n;
      m.positions.emplace_back(r * std::cos(a), r * std::sin(a), z * h);
    }
  }
  const auto at = [n](int z, int k) { return static_cast<std::uint32_t>(z * n + (k % n)); };
  for (int k = 0; k < n; ++k) {
    m.triangles.push_back({at(0, k), at(0, k + 1), at(1, k + 1)});
    m.triangles.push_back({at(0, k), at(1, k + 1), at(1, k)});
  }
  for (int k = 1; k + 1 < n; ++k) {
    m.triangles.push_back({at(1, 0), at(1, k), at(1, k + 1)});  // top, facing +z
    m.triangles.push_back({at(0, 0), at(0, k + 1), at(0, k)});  // bottom, facing -z
  }
  return m;
}

// Closed unit-radius sphere: an octahedron refined `levels` times, projected.
inline TriangleMesh sphere(int levels) {
  TriangleMesh m;
  m.positions = {Vec3(1, 0, 0),  Vec3(-1, 0, 0), Vec3(0, 1, 0),
                 Vec3(0, -1, 0), Vec3(0, 0, 1),  Vec3(0, 0, -1)};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                 {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.positions.push_back(((m.positions[a] + m.positions[b]) * 0.5).normalized());
      const auto v = static_cast<std::uint32_t>(m.positions.size() - 1);
      mid.emplace(key, v);
      return v;
    };
    std::vector<Tri> next;
    for (const Tri& t : m.triangles) {
      const std::uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]),
                          ca = midpoint(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({ab, t[1], bc});
      next.push_back({ca, bc, t[2]});
      next.push_back({ab, bc, ca});
    }
    m.triangles = std::move(next);
  }
  return m;
}

// A brush sample at p (force direction left to the surface normal).
inline StrokeSample sample_at(const Vec3& p, double radius, Material material) {
  StrokeSample s;
  s.position = p;
  s.radius = radius;
  s.material = material;
  return s;
}

// The point of the mesh's surface closest to p.
inline Vec3 on_surface(const TriangleMesh& mesh, const Vec3& p) {
  return TriangleBvh(mesh).closest_point(p).point;
}

struct EdgeCensus {
  std::size_t boundary = 0;      // used once
  std::size_t non_manifold = 0;  // used three times or more
  std::size_t misoriented = 0;   // used twice in the same direction
  double boundary_length = 0.0;
};

inline EdgeCensus census(const TriangleMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<int, int>> uses;  // forward, backward
  for (const Tri& t : m.triangles) {
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t a = t[j], b = t[(j + 1) % 3];
      if (a < b)
        ++uses[{a, b}].first;
      else
        ++uses[{b, a}].second;
    }
  }
  EdgeCensus c;
  for (const auto& [edge, count] : uses) {
    const int total = count.first + count.second;
    if (total == 1) {
      ++c.boundary;
      c.boundary_length += (m.positions[edge.first] - m.positions[edge.second]).norm();
    } else if (total > 2) {
      ++c.non_manifold;
    } else if (count.first != 1) {
      ++c.misoriented;
    }
  }
  return c;
}

// Every leaf's neighbour across edge j is a live leaf that has the same edge
// and points back; a missing neighbour only where the edge is a mesh border.
inline void expect_neighbor_links(const SubdivisionForest& forest) {
  std::size_t checked = 0;
  for (NodeId root = 0; root < forest.base_triangle_count(); ++root) {
    forest.for_each_leaf(root, [&](NodeId leaf) {
      const ForestNode& n = forest.node(leaf);
      for (int j = 0; j < 3; ++j) {
        const NodeId other = n.neighbor[j];
        if (other == kNone) continue;
        const ForestNode& o = forest.node(other);
        ASSERT_TRUE(o.alive && o.is_leaf()) << "leaf " << leaf << " edge " << j;
        bool back = false;
        for (int k = 0; k < 3; ++k) {
          const bool same_edge = (o.v[k] == n.v[(j + 1) % 3] && o.v[(k + 1) % 3] == n.v[j]) ||
                                 (o.v[k] == n.v[j] && o.v[(k + 1) % 3] == n.v[(j + 1) % 3]);
          if (same_edge && o.neighbor[k] == leaf) back = true;
        }
        ASSERT_TRUE(back) << "leaf " << leaf << " edge " << j << " is not linked back";
        ++checked;
      }
    });
  }
  EXPECT_GT(checked, 0u);
}

// Smallest interior angle of a triangle, in degrees.
inline double min_angle_deg(const Vec3& a, const Vec3& b, const Vec3& c) {
  auto angle = [](const Vec3& p, const Vec3& q, const Vec3& r) {
    const Vec3 u = (q - p).normalized(), v = (r - p).normalized();
    return std::acos(std::clamp(u.dot(v), -1.0, 1.0)) * 180.0 / M_PI;
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

}  // namespace shotpaint::test
