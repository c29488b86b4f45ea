#include "shotpaint/geometry/mesh_report.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

// One relative tolerance for "lies on a line": a vertex within this fraction
// of an edge's length from it is on the edge, and a triangle whose height is
// below this fraction of its longest edge has zero area.
constexpr double kCollinearTolerance = 1e-9;

struct EdgeUse {
  std::uint64_t key;  // (smaller vertex << 32) | larger vertex
  std::uint32_t triangle;
};

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

std::uint32_t key_low(std::uint64_t key) { return static_cast<std::uint32_t>(key >> 32); }
std::uint32_t key_high(std::uint64_t key) { return static_cast<std::uint32_t>(key & 0xffffffffu); }

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];  // path halving keeps trees shallow
      x = parent_[x];
    }
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::uint32_t> parent_;
};

// Every distinct edge of every triangle, sorted so the uses of one edge are
// adjacent. A triangle with a repeated corner contributes each distinct edge
// once and no zero-length edge.
std::vector<EdgeUse> sorted_edge_uses(const TriangleMesh& mesh) {
  std::vector<EdgeUse> uses;
  uses.reserve(mesh.triangles.size() * 3);
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const Tri& tri = mesh.triangles[t];
    std::uint64_t keys[3];
    int n = 0;
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t a = tri[j];
      const std::uint32_t b = tri[(j + 1) % 3];
      if (a == b) continue;
      const std::uint64_t key = edge_key(a, b);
      if (std::find(keys, keys + n, key) == keys + n) keys[n++] = key;
    }
    for (int j = 0; j < n; ++j) uses.push_back({keys[j], t});
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.key != y.key ? x.key < y.key : x.triangle < y.triangle;
  });
  return uses;
}

// Uniform hash grid over the boundary vertices. Cells are about one typical
// boundary edge long, so a query along an edge touches a few cells per edge
// length and the whole search stays near-linear in the boundary size.
class VertexGrid {
  using Cell = Eigen::Array<std::int64_t, 3, 1>;

 public:
  VertexGrid(const TriangleMesh& mesh, const std::vector<std::uint32_t>& vertices, double cell)
      : inverse_cell_(1.0 / cell) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
    keyed.reserve(vertices.size());
    for (const std::uint32_t v : vertices)
      keyed.emplace_back(cell_key(cell_of(mesh.positions[v])), v);
    std::sort(keyed.begin(), keyed.end());
    sorted_.reserve(keyed.size());
    for (std::size_t k = 0; k < keyed.size(); ++k) {
      if (k == 0 || keyed[k].first != keyed[k - 1].first) {
        ranges_[keyed[k].first] = {static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k)};
      }
      ranges_[keyed[k].first].second = static_cast<std::uint32_t>(k + 1);
      sorted_.push_back(keyed[k].second);
    }
  }

  // Calls visit(v) for every grid vertex in a cell touching the segment a-b
  // widened by `margin` (each vertex at most once; some farther ones too).
  template <class Visit>
  void for_each_near_segment(const Vec3& a, const Vec3& b, double margin, Visit&& visit) {
    const double cell = 1.0 / inverse_cell_;
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / cell)));
    keys_.clear();
    for (int p = 0; p < pieces; ++p) {
      const Vec3 s = a + (b - a) * (static_cast<double>(p) / pieces);
      const Vec3 e = a + (b - a) * (static_cast<double>(p + 1) / pieces);
      const Eigen::Array3d lo = s.cwiseMin(e).array() - margin;
      const Eigen::Array3d hi = s.cwiseMax(e).array() + margin;
      const Cell c0 = cell_of(lo.matrix());
      const Cell c1 = cell_of(hi.matrix());
      for (std::int64_t x = c0.x(); x <= c1.x(); ++x)
        for (std::int64_t y = c0.y(); y <= c1.y(); ++y)
          for (std::int64_t z = c0.z(); z <= c1.z(); ++z) keys_.push_back(cell_key(Cell(x, y, z)));
    }
    std::sort(keys_.begin(), keys_.end());
    keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
    for (const std::uint64_t key : keys_) {
      const auto it = ranges_.find(key);
      if (it == ranges_.end()) continue;
      for (std::uint32_t k = it->second.first; k < it->second.second; ++k) visit(sorted_[k]);
    }
  }

 private:
  Cell cell_of(const Vec3& p) const {
    // Clamped so absurd coordinates cannot overflow the cast; they only
    // crowd into the outermost cells.
    constexpr double kLimit = 1e15;
    return (p.array() * inverse_cell_).floor().max(-kLimit).min(kLimit).cast<std::int64_t>();
  }
  // Distinct cells may share a key; that only adds candidates, which the
  // exact test then rejects.
  static std::uint64_t cell_key(const Cell& c) {
    std::uint64_t h = 1469598103934665603ull;
    for (int k = 0; k < 3; ++k) {
      h ^= static_cast<std::uint64_t>(c[k]);
      h *= 1099511628211ull;
      h ^= h >> 29;
    }
    return h;
  }

  double inverse_cell_;
  std::vector<std::uint32_t> sorted_;
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> ranges_;
  std::vector<std::uint64_t> keys_;
};

// True when p lies on the open segment a-b: within tolerance of the line and
// farther than that from both ends.
bool strictly_inside_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double length_squared = d.squaredNorm();
  const double tolerance = kCollinearTolerance * std::sqrt(length_squared);
  const double t = (p - a).dot(d) / length_squared;
  if (t <= 0.0 || t >= 1.0) return false;
  if ((p - a).norm() <= tolerance || (p - b).norm() <= tolerance) return false;
  return (p - (a + t * d)).norm() <= tolerance;
}

// A T-junction leaves the edge it sits on unmatched, and the two edges meeting
// at the vertex unmatched too: so only boundary edges and boundary vertices
// need to be compared.
std::size_t count_t_junctions(const TriangleMesh& mesh, const std::vector<EdgeUse>& boundary) {
  if (boundary.empty()) return 0;
  std::vector<std::uint32_t> vertices;
  std::vector<double> lengths;
  vertices.reserve(boundary.size() * 2);
  lengths.reserve(boundary.size());
  for (const EdgeUse& e : boundary) {
    vertices.push_back(key_low(e.key));
    vertices.push_back(key_high(e.key));
    const double length = (mesh.positions[key_low(e.key)] - mesh.positions[key_high(e.key)]).norm();
    if (length > 0.0) lengths.push_back(length);
  }
  if (lengths.empty()) return 0;
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  VertexGrid grid(mesh, vertices, lengths[lengths.size() / 2]);

  std::vector<bool> on_edge(mesh.positions.size(), false);
  std::size_t count = 0;
  for (const EdgeUse& e : boundary) {
    const Vec3& a = mesh.positions[key_low(e.key)];
    const Vec3& b = mesh.positions[key_high(e.key)];
    const double length = (b - a).norm();
    if (length == 0.0) continue;
    const Tri& owner = mesh.triangles[e.triangle];
    grid.for_each_near_segment(a, b, kCollinearTolerance * length, [&](std::uint32_t v) {
      if (on_edge[v] || v == owner[0] || v == owner[1] || v == owner[2]) return;
      if (strictly_inside_segment(mesh.positions[v], a, b)) {
        on_edge[v] = true;
        ++count;
      }
    });
  }
  return count;
}

void check_input(const TriangleMesh& mesh) {
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (const std::uint32_t v : mesh.triangles[t]) {
      if (v >= mesh.positions.size()) {
        throw InvalidInputError("analyze_mesh: triangle " + std::to_string(t) +
                                " refers to vertex " + std::to_string(v) + " of " +
                                std::to_string(mesh.positions.size()));
      }
      if (!mesh.positions[v].allFinite()) {
        throw InvalidInputError("analyze_mesh: vertex " + std::to_string(v) +
                                " has a non-finite coordinate");
      }
    }
  }
}

}  // namespace

MeshReport analyze_mesh(const TriangleMesh& mesh) {
  check_input(mesh);
  MeshReport report;
  report.triangles = mesh.triangles.size();

  std::vector<bool> used(mesh.positions.size(), false);
  for (const Tri& t : mesh.triangles) {
    for (const std::uint32_t v : t) {
      if (!used[v]) {
        used[v] = true;
        ++report.vertices;
        report.bounds.extend(mesh.positions[v]);
      }
    }
    const Vec3& a = mesh.positions[t[0]];
    const Vec3& b = mesh.positions[t[1]];
    const Vec3& c = mesh.positions[t[2]];
    const double twice_area = (b - a).cross(c - a).norm();
    report.area += 0.5 * twice_area;
    const double longest_squared =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    // twice_area / longest edge is the height over that edge.
    const bool flat = twice_area <= kCollinearTolerance * longest_squared;
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0] || flat) ++report.degenerate_faces;
  }

  const std::vector<EdgeUse> uses = sorted_edge_uses(mesh);
  UnionFind components(mesh.triangles.size());
  std::vector<EdgeUse> boundary;
  for (std::size_t begin = 0; begin < uses.size();) {
    std::size_t end = begin + 1;
    while (end < uses.size() && uses[end].key == uses[begin].key) {
      components.unite(uses[begin].triangle, uses[end].triangle);
      ++end;
    }
    if (end - begin == 1) boundary.push_back(uses[begin]);
    if (end - begin >= 3) ++report.non_manifold_edges;
    begin = end;
  }
  report.boundary_edges = boundary.size();
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    if (components.find(t) == t) ++report.components;
  }
  report.t_junctions = count_t_junctions(mesh, boundary);
  report.closed = report.boundary_edges == 0 && report.non_manifold_edges == 0;
  return report;
}

}  // namespace shotpaint
