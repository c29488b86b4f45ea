// Private to curve_repaint.cpp: its second half. Once every curve has been
// followed over the mesh (the cut plan: cut points and the curve pieces
// between them), the touched triangles are cut along it and repainted.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "shotpaint/geometry/boundary/curve_repaint.h"

namespace shotpaint::repaint_detail {

inline std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
  return (std::uint64_t{a} << 32) | b;
}
inline std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return a < b ? pair_key(a, b) : pair_key(b, a);
}
inline std::uint32_t high(std::uint64_t key) { return static_cast<std::uint32_t>(key >> 32); }
inline std::uint32_t low(std::uint64_t key) { return static_cast<std::uint32_t>(key); }
inline bool has(const Tri& t, std::uint32_t v) { return t[0] == v || t[1] == v || t[2] == v; }

inline std::string where(const Vec3& p) {
  return "(" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) +
         ")";
}

// Triangles around each vertex in one flat array, built once by counting.
class VertexFans {
 public:
  explicit VertexFans(const TriangleMesh& mesh) : start_(mesh.positions.size() + 1, 0) {
    for (const Tri& t : mesh.triangles) {
      for (const std::uint32_t v : t) ++start_[v + 1];
    }
    for (std::size_t v = 1; v < start_.size(); ++v) start_[v] += start_[v - 1];
    list_.resize(start_.back());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
      for (const std::uint32_t v : mesh.triangles[t]) list_[fill[v]++] = t;
    }
  }
  std::span<const std::uint32_t> of(std::uint32_t v) const {
    return {list_.data() + start_[v], list_.data() + start_[v + 1]};
  }

 private:
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> list_;
};

struct CutPlan {
  struct Cut {
    std::vector<std::uint32_t> interior;               // points strictly inside
    std::vector<std::array<std::uint32_t, 2>> chords;  // curve pieces across the triangle
  };
  std::vector<Vec3> added;  // new vertices, numbered after the input's
  // Cut points on each edge (by edge_key): parameter from the smaller vertex, id.
  std::unordered_map<std::uint64_t, std::vector<std::pair<double, std::uint32_t>>> edge_points;
  std::unordered_map<std::uint32_t, Cut> cuts;  // by input triangle
  // Every curve edge both ways (pair_key(from, to)): the material on its left.
  std::unordered_map<std::uint64_t, Material> left_of;

  // The vertices on edge from -> to in order: its ends and its cut points.
  // Precondition: edge_points sorted.
  std::vector<std::uint32_t> ordered_edge_points(std::uint32_t from, std::uint32_t to) const;
};

// Cuts every triangle holding a chord, an interior point or a cut point on an
// edge (so neighbours stay conforming) and repaints: triangles beside a curve
// edge take the material on their side and hand it on across other edges to
// triangles of another material. Throws InvalidInputError when curves cross.
RepaintResult cut_and_repaint(const LeafMesh& in, const VertexFans& fans, const CutPlan& plan);

}  // namespace shotpaint::repaint_detail
