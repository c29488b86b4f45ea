#include "shotpaint/haptics/force_shading.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/median_split_tree.h"

namespace shotpaint::haptics {
namespace {

constexpr std::uint32_t kLeafSize = 8;
constexpr std::uint32_t kMomentsFrom = 64;  // subtrees this large keep their moments
constexpr int kStackSize = 64;  // a median-split tree over < 2^32 vertices is under 32 deep

void check_indices(const TriangleMesh& mesh, const char* who) {
  const std::size_t n = mesh.positions.size();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (std::uint32_t v : mesh.triangles[t]) {
      if (v >= n) {
        throw InvalidInputError(std::string(who) + ": triangle " + std::to_string(t) +
                                " uses vertex " + std::to_string(v) + " but the mesh has " +
                                std::to_string(n) + " vertices");
      }
    }
  }
}

double angle_between(const Vec3& u, const Vec3& v) {
  // atan2 of cross and dot stays accurate for angles near 0 and pi, where acos does not.
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

double box_distance_squared(const Box3& box, const Vec3& p) {
  return (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0).squaredNorm();
}

// Groups of triangle corners around a vertex that share one normal.
struct CornerGroups {
  std::vector<std::uint32_t> parent;
  explicit CornerGroups(std::size_t n) : parent(n) {
    for (std::size_t i = 0; i < n; ++i) parent[i] = static_cast<std::uint32_t>(i);
  }
  std::uint32_t find(std::uint32_t c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  }
  void unite(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

}  // namespace

std::vector<std::array<std::uint32_t, 3>> triangle_neighbours(const TriangleMesh& mesh) {
  struct EdgeUse {
    std::uint32_t lo, hi, triangle, edge;
  };
  const auto n = static_cast<std::uint32_t>(mesh.triangles.size());
  std::vector<EdgeUse> uses;
  uses.reserve(3 * std::size_t(n));
  for (std::uint32_t t = 0; t < n; ++t) {
    for (std::uint32_t j = 0; j < 3; ++j) {
      const std::uint32_t a = mesh.triangles[t][j], b = mesh.triangles[t][(j + 1) % 3];
      uses.push_back({std::min(a, b), std::max(a, b), t, j});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi < y.hi;
  });
  constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::vector<std::array<std::uint32_t, 3>> neighbours(n, {kNone, kNone, kNone});
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t end = i + 1;
    while (end < uses.size() && uses[end].lo == uses[i].lo && uses[end].hi == uses[i].hi) ++end;
    if (end - i == 2) {  // a border or a non-manifold edge links nothing
      neighbours[uses[i].triangle][uses[i].edge] = uses[i + 1].triangle;
      neighbours[uses[i + 1].triangle][uses[i + 1].edge] = uses[i].triangle;
    }
    i = end;
  }
  return neighbours;
}

std::vector<Vec3> vertex_normals(const TriangleMesh& mesh, VertexNormalWeighting weighting) {
  check_indices(mesh, "vertex normals");
  std::vector<Vec3> normals(mesh.positions.size(), Vec3::Zero());
  for (const Tri& t : mesh.triangles) {
    const Vec3& a = mesh.positions[t[0]];
    const Vec3& b = mesh.positions[t[1]];
    const Vec3& c = mesh.positions[t[2]];
    const Vec3 cross = (b - a).cross(c - a);  // length = twice the area
    const double length = cross.norm();
    if (!(length > 0.0)) continue;
    const Vec3 unit = cross / length;
    if (weighting == VertexNormalWeighting::kArea) {
      for (std::uint32_t v : t) normals[v] += 0.5 * cross;
      continue;
    }
    const Vec3* p[3] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k) {
      const Vec3 e1 = *p[(k + 1) % 3] - *p[k];
      const Vec3 e2 = *p[(k + 2) % 3] - *p[k];
      normals[t[k]] += angle_between(e1, e2) * unit;
    }
  }
  for (Vec3& n : normals) {
    const double length = n.norm();
    n = length > 0.0 ? Vec3(n / length) : Vec3::Zero();
  }
  return normals;
}

Vec3 interpolated_normal(const TriangleMesh& mesh, const std::vector<Vec3>& normals,
                         const SurfaceHit& hit) {
  const Tri& t = mesh.triangles[hit.triangle];
  const Vec3 blend = hit.barycentric[0] * normals[t[0]] + hit.barycentric[1] * normals[t[1]] +
                     hit.barycentric[2] * normals[t[2]];
  const double length = blend.norm();
  return length > 0.0 ? Vec3(blend / length) : Vec3::Zero();
}

ShadedNormals::ShadedNormals(const TriangleMesh& mesh, const ShadingOptions& options)
    : mesh_(mesh),
      options_(options),
      normals_(haptics::vertex_normals(mesh, options.vertex_weighting)) {
  if (!(options.crease_angle_deg >= 0.0 && options.crease_angle_deg <= 180.0)) {
    throw InvalidInputError("shading: crease_angle_deg must be in [0, 180] (got " +
                            std::to_string(options.crease_angle_deg) + ")");
  }
  build_corner_normals();
  // Vertices without a normal would only add zeros to every average.
  for (std::uint32_t v = 0; v < normals_.size(); ++v) {
    if (normals_[v].squaredNorm() > 0.0) order_.push_back(v);
  }
  const auto n = static_cast<std::uint32_t>(order_.size());
  nodes_.reserve(2 * (n / kLeafSize + 1));
  if (n > 0) {
    build_median_split(
        nodes_, order_, 0, n, kLeafSize,
        [&](std::uint32_t v) -> const Vec3& { return mesh_.positions[v]; },
        [&](Box3& box, std::uint32_t v) { box.extend(mesh_.positions[v]); },
        [&](std::uint32_t index, std::uint32_t begin, std::uint32_t end) {
          add_moments(index, begin, end);
        });
  }
}

void ShadedNormals::build_corner_normals() {
  // Corners of two triangles that meet across a smooth edge, at that edge's
  // two vertices, share a normal; chaining such pairs round a vertex gives
  // the groups between its creases.
  const auto n = static_cast<std::uint32_t>(mesh_.triangles.size());
  std::vector<Vec3> face(n);
  std::vector<double> weight(3 * std::size_t(n), 0.0);
  for (std::uint32_t t = 0; t < n; ++t) {
    const Tri& tri = mesh_.triangles[t];
    const Vec3* p[3] = {&mesh_.positions[tri[0]], &mesh_.positions[tri[1]],
                        &mesh_.positions[tri[2]]};
    const Vec3 cross = (*p[1] - *p[0]).cross(*p[2] - *p[0]);
    const double length = cross.norm();
    face[t] = length > 0.0 ? Vec3(cross / length) : Vec3::Zero();
    for (int k = 0; k < 3; ++k) {
      weight[3 * t + k] = options_.vertex_weighting == VertexNormalWeighting::kArea
                              ? 0.5 * length
                              : angle_between(*p[(k + 1) % 3] - *p[k], *p[(k + 2) % 3] - *p[k]);
    }
  }
  const double cos_crease = std::cos(options_.crease_angle_deg * M_PI / 180.0);
  const auto neighbours = triangle_neighbours(mesh_);
  CornerGroups groups(3 * std::size_t(n));
  for (std::uint32_t t = 0; t < n; ++t) {
    for (std::uint32_t j = 0; j < 3; ++j) {
      const std::uint32_t u = neighbours[t][j];
      if (u == 0xFFFFFFFFu || u < t) continue;
      // A degenerate triangle has no normal to crease against: it links its fan.
      const bool flat = face[t].squaredNorm() == 0.0 || face[u].squaredNorm() == 0.0;
      if (!flat && face[t].dot(face[u]) < cos_crease) continue;
      for (std::uint32_t side = 0; side < 2; ++side) {
        const std::uint32_t v = mesh_.triangles[t][(j + side) % 3];
        for (std::uint32_t k = 0; k < 3; ++k) {
          if (mesh_.triangles[u][k] == v) groups.unite(3 * t + (j + side) % 3, 3 * u + k);
        }
      }
    }
  }
  std::vector<Vec3> sum(3 * std::size_t(n), Vec3::Zero());
  for (std::uint32_t c = 0; c < 3 * n; ++c) sum[groups.find(c)] += weight[c] * face[c / 3];
  corner_normals_.resize(3 * std::size_t(n));
  for (std::uint32_t c = 0; c < 3 * n; ++c) {
    const Vec3& s = sum[groups.find(c)];
    const double length = s.norm();
    corner_normals_[c] = length > 0.0 ? Vec3(s / length) : Vec3::Zero();
  }
}

void ShadedNormals::add_moments(std::uint32_t index, std::uint32_t begin, std::uint32_t end) {
  const Box3& box = nodes_[index].box;
  if (nodes_[index].count == 0 && end - begin >= kMomentsFrom) {
    Moments m;
    m.origin = 0.5 * (box.min + box.max);
    for (std::uint32_t i = begin; i < end; ++i) {
      const std::uint32_t v = order_[i];
      const Vec3& n = normals_[v];
      const Vec3 y = mesh_.positions[v] - m.origin;
      const double y2 = y.squaredNorm();
      const Eigen::Matrix3d yy = y * y.transpose();
      m.s0 += n;
      m.s1 += n * y.transpose();
      m.s2 += y2 * n;
      for (int k = 0; k < 3; ++k) m.m[std::size_t(k)] += n[k] * yy;
      m.s3 += y2 * n * y.transpose();
      m.s4 += y2 * y2 * n;
    }
    nodes_[index].moments = static_cast<std::uint32_t>(moments_.size());
    moments_.push_back(m);
  }
}

// Sum over the subtree of (smooth) q_v^2 / r^4 n_v, q_v = r^2 - |x_v - c|^2,
// expanded in the moments: with y about the origin and d = c - origin,
// q = A + 2 y.d - |y|^2, A = r^2 - |d|^2, so
// sum n q^2 = A^2 s0 + 4 [d^T m_i d] + s4 + 4 A s1 d - 2 A s2 - 4 s3 d.
Vec3 ShadedNormals::weighted_sum(const Moments& m, const Vec3& centre, double r2,
                                 bool smooth) const {
  if (!smooth) return m.s0;
  const Vec3 d = centre - m.origin;
  const double a = r2 - d.squaredNorm();
  Vec3 quadratic;
  for (int k = 0; k < 3; ++k) quadratic[k] = d.dot(m.m[std::size_t(k)] * d);
  const Vec3 sum = a * a * m.s0 + 4.0 * quadratic + m.s4 + 4.0 * a * (m.s1 * d) - 2.0 * a * m.s2 -
                   4.0 * (m.s3 * d);
  return sum / (r2 * r2);
}

Vec3 ShadedNormals::at(const SurfaceHit& hit) const {
  const Vec3* corner = &corner_normals_[3 * std::size_t(hit.triangle)];
  const Vec3 blend = hit.barycentric[0] * corner[0] + hit.barycentric[1] * corner[1] +
                     hit.barycentric[2] * corner[2];
  const double length = blend.norm();
  return length > 0.0 ? Vec3(blend / length) : Vec3::Zero();
}

Vec3 ShadedNormals::in_sphere(const SurfaceHit& contact, double radius) const {
  const Vec3 at_contact = at(contact);
  if (!(radius > 0.0) || nodes_.empty()) return at_contact;
  const bool smooth = options_.sphere_weighting == SphereNormalWeighting::kSmooth;
  const Vec3& centre = contact.point;
  const double r2 = radius * radius;
  // The contact's own normal makes the smooth average continuous where the
  // last vertex leaves the sphere; the paper's uniform average has no such term.
  Vec3 sum = smooth ? at_contact : Vec3::Zero();
  std::uint32_t stack[kStackSize];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t index = stack[--top];
    const Node& node = nodes_[index];
    if (box_distance_squared(node.box, centre) >= r2) continue;
    if (node.moments != 0xFFFFFFFFu) {
      // The box's farthest corner from the centre inside the sphere: every
      // vertex below counts, and the moments give their sum.
      const Vec3 far =
          (node.box.min - centre).cwiseAbs().cwiseMax((node.box.max - centre).cwiseAbs());
      if (far.squaredNorm() < r2) {
        sum += weighted_sum(moments_[node.moments], centre, r2, smooth);
        continue;
      }
    }
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const std::uint32_t v = order_[i];
        const double d2 = (mesh_.positions[v] - centre).squaredNorm();
        if (d2 >= r2) continue;
        const double falloff = 1.0 - d2 / r2;
        sum += (smooth ? falloff * falloff : 1.0) * normals_[v];
      }
      continue;
    }
    if (top + 2 > kStackSize) continue;  // unreachable for a median-split tree
    stack[top++] = node.first;
    stack[top++] = index + 1;
  }
  const double length = sum.norm();
  return length > 0.0 ? Vec3(sum / length) : at_contact;
}

std::size_t ShadedNormals::memory_bytes() const {
  return (normals_.capacity() + corner_normals_.capacity()) * sizeof(Vec3) +
         nodes_.capacity() * sizeof(Node) + moments_.capacity() * sizeof(Moments) +
         order_.capacity() * sizeof(std::uint32_t);
}

}  // namespace shotpaint::haptics
