#include "shotpaint/geometry/boundary/boundary_trace.h"

#include <algorithm>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

// A boundary edge, directed so that `left` (the higher material id) is the
// triangle whose winding runs from -> to.
struct DirectedEdge {
  std::uint32_t from;
  std::uint32_t to;
  Material left;
  Material right;
};

// What the boundary edges at one vertex look like. Counts saturate; anything
// above two already makes the vertex a junction.
struct VertexTally {
  std::uint16_t pair = 0;  // (left << 8) | right of the first edge; 0 = none yet
  bool several_pairs = false;
  bool on_border = false;
  std::uint8_t in = 0;
  std::uint8_t out = 0;
};

enum class VertexRole : std::uint8_t { kPassThrough, kJunction, kBorder };

std::string edge_name(std::uint32_t a, std::uint32_t b) {
  return "(" + std::to_string(a) + ", " + std::to_string(b) + ")";
}

// Per vertex: the one material of its triangles, or kMixed when they differ.
constexpr std::uint16_t kUnseen = 0xFFFF;
constexpr std::uint16_t kMixed = 0xFFFE;

// Validates the arrays and finds the vertices where materials change. Only
// edges at such vertices can be boundaries or matter for them, which lets the
// edge pass below skip the (usually vast) uniformly painted part of the mesh.
std::vector<std::uint16_t> vertex_materials(const LeafMesh& leaves) {
  const auto& tris = leaves.mesh.triangles;
  if (leaves.materials.size() != tris.size()) {
    throw InvalidInputError("trace_boundaries: " + std::to_string(leaves.materials.size()) +
                            " materials for " + std::to_string(tris.size()) + " triangles");
  }
  // Half-edge ids t * 3 + j must fit in 32 bits.
  if (tris.size() > std::numeric_limits<std::uint32_t>::max() / 3) {
    throw InvalidInputError("trace_boundaries: too many triangles (" + std::to_string(tris.size()) +
                            ")");
  }
  const std::size_t vertex_count = leaves.mesh.positions.size();
  std::vector<std::uint16_t> material(vertex_count, kUnseen);
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const Tri& tri = tris[t];
    if (tri[0] >= vertex_count || tri[1] >= vertex_count || tri[2] >= vertex_count) {
      throw InvalidInputError("trace_boundaries: triangle " + std::to_string(t) +
                              " uses a vertex beyond the " + std::to_string(vertex_count) +
                              " there are (" + std::to_string(tri[0]) + ", " +
                              std::to_string(tri[1]) + ", " + std::to_string(tri[2]) + ")");
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) {
      throw TopologyError("trace_boundaries: triangle " + std::to_string(t) +
                          " repeats a vertex: " + std::to_string(tri[0]) + ", " +
                          std::to_string(tri[1]) + ", " + std::to_string(tri[2]));
    }
    const Material m = leaves.materials[t];
    for (const std::uint32_t v : tri) {
      std::uint16_t& x = material[v];
      if (x != m) x = x == kUnseen ? m : kMixed;
    }
  }
  return material;
}

void tally_edge(std::vector<VertexTally>& tally, const DirectedEdge& e) {
  const auto pair = static_cast<std::uint16_t>((e.left << 8) | e.right);
  for (const std::uint32_t v : {e.from, e.to}) {
    VertexTally& t = tally[v];
    if (t.pair == 0) {
      t.pair = pair;
    } else if (t.pair != pair) {
      t.several_pairs = true;
    }
  }
  if (tally[e.from].out < 255) ++tally[e.from].out;
  if (tally[e.to].in < 255) ++tally[e.to].in;
}

// Finds every boundary edge and marks the mesh-border vertices among those
// where materials change. Half-edges at such vertices are bucketed by their
// smaller vertex (a counting sort, so linear time); inside a bucket, the few
// entries are sorted by the other vertex so that the uses of one edge sit
// together. Sorting the packed (other, half-edge) keys also fixes the output
// order independently of how the buckets were filled.
std::vector<DirectedEdge> collect_boundary_edges(const LeafMesh& leaves,
                                                 const std::vector<std::uint16_t>& material,
                                                 std::vector<VertexTally>& tally) {
  const auto& tris = leaves.mesh.triangles;
  const std::size_t vertex_count = leaves.mesh.positions.size();
  auto mixed = [&](std::uint32_t v) { return material[v] == kMixed; };

  // Only triangles with a mixed corner are looked at again.
  std::vector<std::uint32_t> bucket(vertex_count + 1, 0);
  std::vector<std::uint32_t> near_boundary;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const Tri& tri = tris[t];
    const bool m0 = mixed(tri[0]), m1 = mixed(tri[1]), m2 = mixed(tri[2]);
    if (!(m0 || m1 || m2)) continue;
    near_boundary.push_back(static_cast<std::uint32_t>(t));
    if (m0 || m1) ++bucket[std::min(tri[0], tri[1])];
    if (m1 || m2) ++bucket[std::min(tri[1], tri[2])];
    if (m2 || m0) ++bucket[std::min(tri[2], tri[0])];
  }
  std::uint32_t running = 0;
  for (std::size_t v = 0; v <= vertex_count; ++v) {
    running += bucket[v];
    bucket[v] = running;  // end of v's bucket for now
  }
  // Filling backwards leaves bucket[v] at the start of v's range.
  std::unique_ptr<std::uint64_t[]> keys(new std::uint64_t[running]);
  for (const std::uint32_t t : near_boundary) {
    for (std::uint32_t j = 0; j < 3; ++j) {
      const std::uint32_t u = tris[t][j], w = tris[t][j == 2 ? 0 : j + 1];
      if (!mixed(u) && !mixed(w)) continue;
      keys[--bucket[std::min(u, w)]] = (std::uint64_t{std::max(u, w)} << 32) | (t * 3 + j);
    }
  }

  std::vector<DirectedEdge> edges;
  auto runs_forward = [&](std::uint32_t half_edge, std::uint32_t a) {
    return tris[half_edge / 3][half_edge % 3] == a;
  };
  for (std::uint32_t a = 0; a < vertex_count; ++a) {
    std::uint64_t* first = keys.get() + bucket[a];
    std::uint64_t* last = keys.get() + bucket[a + 1];
    if (last - first <= 16) {
      for (std::uint64_t* i = first + 1; i < last; ++i) {
        const std::uint64_t k = *i;
        std::uint64_t* j = i;
        for (; j > first && *(j - 1) > k; --j) *j = *(j - 1);
        *j = k;
      }
    } else {
      std::sort(first, last);  // a high-valence vertex
    }
    while (first < last) {
      const auto b = static_cast<std::uint32_t>(*first >> 32);
      std::uint64_t* run_end = first + 1;
      while (run_end < last && static_cast<std::uint32_t>(*run_end >> 32) == b) ++run_end;
      const auto h0 = static_cast<std::uint32_t>(*first);
      if (run_end - first == 1) {
        tally[a].on_border = tally[b].on_border = true;
      } else if (run_end - first > 2) {
        // A fin inside one material leaves the sides of nothing in doubt.
        const Material m = leaves.materials[h0 / 3];
        if (std::all_of(first, run_end, [&](std::uint64_t k) {
              return leaves.materials[static_cast<std::uint32_t>(k) / 3] == m;
            })) {
          first = run_end;
          continue;
        }
        std::string users;
        for (std::uint64_t* k = first; k < run_end; ++k) {
          users += (k == first ? "" : ", ") + std::to_string(static_cast<std::uint32_t>(*k) / 3);
        }
        throw TopologyError("trace_boundaries: edge " + edge_name(a, b) + " is shared by " +
                            std::to_string(run_end - first) + " triangles (" + users +
                            ") of different materials, so its sides are ambiguous");
      } else {
        const auto h1 = static_cast<std::uint32_t>(first[1]);
        const Material m0 = leaves.materials[h0 / 3], m1 = leaves.materials[h1 / 3];
        if (m0 != m1) {
          const bool forward0 = runs_forward(h0, a);
          if (forward0 == runs_forward(h1, a)) {
            throw TopologyError("trace_boundaries: triangles " + std::to_string(h0 / 3) + " and " +
                                std::to_string(h1 / 3) + " both run edge " + edge_name(a, b) +
                                " the same way (inconsistent orientation), so its sides "
                                "are ambiguous");
          }
          // The left side belongs to the higher material.
          const bool left_forward = (m0 > m1) == forward0;
          DirectedEdge e{left_forward ? a : b, left_forward ? b : a, std::max(m0, m1),
                         std::min(m0, m1)};
          tally_edge(tally, e);
          edges.push_back(e);
        }
      }
      first = run_end;
    }
  }
  return edges;
}

// Junctions win over borders: a vertex where several curves meet is the more
// telling end. A vertex that is neither but still has no single way through
// (only possible where the mesh is pinched at the vertex) is a junction too.
VertexRole role_of(const VertexTally& t) {
  if (t.several_pairs || t.in + t.out > 2) return VertexRole::kJunction;
  if (t.on_border) return VertexRole::kBorder;
  if (t.in == 1 && t.out == 1) return VertexRole::kPassThrough;
  return VertexRole::kJunction;
}

CurveEnd end_of(VertexRole role) {
  return role == VertexRole::kBorder ? CurveEnd::kBorder : CurveEnd::kJunction;
}

}  // namespace

std::vector<BoundaryCurve> trace_boundaries(const LeafMesh& leaves) {
  const std::vector<std::uint16_t> material = vertex_materials(leaves);
  const std::size_t vertex_count = leaves.mesh.positions.size();
  std::vector<VertexTally> tally(vertex_count);
  const std::vector<DirectedEdge> edges = collect_boundary_edges(leaves, material, tally);

  // At a pass-through vertex the one outgoing edge continues the curve.
  std::vector<std::uint32_t> out_edge(vertex_count, 0);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    out_edge[edges[i].from] = static_cast<std::uint32_t>(i);
  }
  std::vector<std::uint8_t> used(edges.size(), 0);
  std::vector<BoundaryCurve> curves;

  // Follows the curve from edge `first` until a stop vertex, or back round to
  // `first` when it is a loop.
  auto walk = [&](std::uint32_t first) {
    BoundaryCurve c;
    c.left = edges[first].left;
    c.right = edges[first].right;
    c.vertices.push_back(edges[first].from);
    std::uint32_t e = first;
    while (true) {
      if (used[e]) throw std::logic_error("trace_boundaries: boundary edge walked twice");
      used[e] = 1;
      const std::uint32_t head = edges[e].to;
      if (role_of(tally[head]) != VertexRole::kPassThrough) {
        c.vertices.push_back(head);
        c.start = end_of(role_of(tally[edges[first].from]));
        c.end = end_of(role_of(tally[head]));
        break;
      }
      e = out_edge[head];
      if (e == first) {
        c.closed = true;
        break;
      }
      c.vertices.push_back(head);
    }
    if (c.closed) {
      // A loop has no natural start: begin at its smallest vertex id.
      std::rotate(c.vertices.begin(), std::min_element(c.vertices.begin(), c.vertices.end()),
                  c.vertices.end());
    }
    c.points.reserve(c.vertices.size());
    for (const std::uint32_t v : c.vertices) c.points.push_back(leaves.mesh.positions[v]);
    curves.push_back(std::move(c));
  };

  for (std::uint32_t i = 0; i < edges.size(); ++i) {
    if (role_of(tally[edges[i].from]) != VertexRole::kPassThrough) walk(i);
  }
  // Whatever is left runs through pass-through vertices only: closed loops.
  for (std::uint32_t i = 0; i < edges.size(); ++i) {
    if (!used[i]) walk(i);
  }

  // Curves are edge-disjoint, so two of them never share their whole vertex
  // sequence and this order is total.
  std::vector<std::uint32_t> smallest(curves.size());
  std::vector<std::uint32_t> order(curves.size());
  for (std::size_t i = 0; i < curves.size(); ++i) {
    smallest[i] = *std::min_element(curves[i].vertices.begin(), curves[i].vertices.end());
    order[i] = static_cast<std::uint32_t>(i);
  }
  std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
    if (smallest[x] != smallest[y]) return smallest[x] < smallest[y];
    return curves[x].vertices < curves[y].vertices;
  });
  std::vector<BoundaryCurve> sorted;
  sorted.reserve(curves.size());
  for (const std::uint32_t i : order) sorted.push_back(std::move(curves[i]));
  return sorted;
}

}  // namespace shotpaint
