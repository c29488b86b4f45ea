#include "shotpaint/geometry/boundary/boundary_trim.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "shotpaint/geometry/boundary/boundary_trace.h"
#include "shotpaint/geometry/boundary/surface_projection.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"
#include "shotpaint/geometry/paint/subdivision.h"
#include "shotpaint/geometry/primitive_distance.h"

namespace shotpaint {
namespace {

std::string format_point(const Vec3& p) {
  return "(" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) +
         ")";
}

bool finite(const Vec3& p) { return p.allFinite(); }

void validate(const TrimRequest& request, const TrimOptions& options) {
  const auto positive = [](double value, const char* what) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw InvalidInputError(std::string("trim: ") + what + " must be a positive number, got " +
                              std::to_string(value));
    }
  };
  positive(options.max_edge_length, "max_edge_length");
  positive(options.snap_factor, "snap_factor");
  if (!(options.refine_factor >= 1.0) || !std::isfinite(options.refine_factor)) {
    throw InvalidInputError("trim: refine_factor must be at least 1, got " +
                            std::to_string(options.refine_factor));
  }
  if (request.region >= kMaterialCount) {
    throw InvalidInputError("trim: region material " + std::to_string(request.region) +
                            " is out of range (0.." + std::to_string(kMaterialCount - 1) + ")");
  }
  if (!finite(request.from) || !finite(request.to)) {
    throw InvalidInputError("trim: from and to must be finite points");
  }
  if (request.line.empty()) throw InvalidInputError("trim: the line is empty");
  for (std::size_t i = 0; i < request.line.size(); ++i) {
    if (!finite(request.line[i])) {
      throw InvalidInputError("trim: line point " + std::to_string(i) + " is not finite");
    }
  }
}

// The user's line moved onto the surface; every point must already be close.
std::vector<Vec3> snap_line(const TriangleBvh& surface, const std::vector<Vec3>& line,
                            double snap) {
  std::vector<Vec3> out;
  out.reserve(line.size());
  for (std::size_t i = 0; i < line.size(); ++i) {
    const SurfaceHit hit = surface.closest_point(line[i], snap);
    if (!hit.found()) {
      const double d = surface.closest_point(line[i]).distance;
      throw InvalidInputError("trim: line point " + std::to_string(i) + " " +
                              format_point(line[i]) + " is " + std::to_string(d) +
                              " from the surface (at most " + std::to_string(snap) + " allowed)");
    }
    out.push_back(hit.point);
  }
  return out;
}

// The leaves around the region's boundary as a leaf mesh, with the forest
// vertex id of each of its vertices. Every leaf touching a vertex of the
// region's boundary is included, so each such vertex keeps its whole ring and
// tracing sees there exactly what it would see on the whole mesh (the same
// boundary edges, junctions and mesh borders), at the cost of two scans over
// the node array instead of extracting every leaf.
struct BoundaryPatch {
  LeafMesh leaves;  // base_of is left empty: tracing does not read it
  std::vector<VertexId> forest_vertex;
};

BoundaryPatch boundary_patch(const SubdivisionForest& forest, Material region) {
  std::vector<std::uint8_t> on_boundary(forest.vertex_capacity(), 0);
  const auto live_leaf = [&](NodeId id) {
    const ForestNode& n = forest.node(id);
    return n.alive && n.is_leaf();
  };
  for (NodeId id = 0; id < forest.node_capacity(); ++id) {
    if (!live_leaf(id)) continue;
    const ForestNode& n = forest.node(id);
    if (n.material != region) continue;
    for (int j = 0; j < 3; ++j) {
      if (n.neighbor[j] == kNone || forest.node(n.neighbor[j]).material == region) continue;
      on_boundary[n.v[j]] = on_boundary[n.v[(j + 1) % 3]] = 1;
    }
  }
  BoundaryPatch patch;
  std::vector<std::uint32_t> compact(forest.vertex_capacity(), kNone);
  for (NodeId id = 0; id < forest.node_capacity(); ++id) {
    if (!live_leaf(id)) continue;
    const ForestNode& n = forest.node(id);
    if (!on_boundary[n.v[0]] && !on_boundary[n.v[1]] && !on_boundary[n.v[2]]) continue;
    Tri t;
    for (int k = 0; k < 3; ++k) {
      std::uint32_t& c = compact[n.v[k]];
      if (c == kNone) {
        c = static_cast<std::uint32_t>(patch.forest_vertex.size());
        patch.forest_vertex.push_back(n.v[k]);
        patch.leaves.mesh.positions.push_back(forest.position(n.v[k]));
      }
      t[k] = c;
    }
    patch.leaves.mesh.triangles.push_back(t);
    patch.leaves.materials.push_back(n.material);
  }
  return patch;
}

double polyline_distance_squared(const Vec3& p, const std::vector<Vec3>& points, bool closed) {
  if (points.size() == 1) return (p - points[0]).squaredNorm();
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = points.size();
  const std::size_t segments = closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    best = std::min(best, point_segment_distance_squared(p, points[i], points[(i + 1) % n]));
  }
  return best;
}

std::size_t nearest_vertex(const BoundaryCurve& curve, const Vec3& p) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < curve.points.size(); ++i) {
    if ((curve.points[i] - p).squaredNorm() < (curve.points[best] - p).squaredNorm()) best = i;
  }
  return best;
}

// The curve of `region`'s boundary that both from and to lie near.
const BoundaryCurve& pick_curve(const std::vector<BoundaryCurve>& curves,
                                const TrimRequest& request, double snap) {
  const double snap2 = snap * snap;
  const BoundaryCurve* best = nullptr;
  double best_sum = std::numeric_limits<double>::infinity();
  double from_nearest = best_sum, to_nearest = best_sum;
  for (const BoundaryCurve& c : curves) {
    if (c.left != request.region && c.right != request.region) continue;
    const double df = polyline_distance_squared(request.from, c.points, c.closed);
    const double dt = polyline_distance_squared(request.to, c.points, c.closed);
    from_nearest = std::min(from_nearest, df);
    to_nearest = std::min(to_nearest, dt);
    if (df <= snap2 && dt <= snap2 && df + dt < best_sum) {
      best = &c;
      best_sum = df + dt;
    }
  }
  if (best) return *best;
  const std::string region = "material " + std::to_string(request.region);
  if (!std::isfinite(from_nearest)) {
    throw InvalidInputError("trim: " + region + " has no boundary to trim");
  }
  const auto far = [&](const char* name, const Vec3& p, double d2) {
    return InvalidInputError("trim: " + std::string(name) + " " + format_point(p) + " is " +
                             std::to_string(std::sqrt(d2)) + " from the boundary of " + region +
                             " (at most " + std::to_string(snap) + " allowed)");
  };
  if (from_nearest > snap2) throw far("from", request.from, from_nearest);
  if (to_nearest > snap2) throw far("to", request.to, to_nearest);
  throw InvalidInputError("trim: from and to lie on different boundary curves of " + region);
}

// Curve indices from `start`, stepping by `step` (+1 or -1), up to and
// including `stop`. Open curves never wrap.
std::vector<std::size_t> walk_to(const BoundaryCurve& curve, std::size_t start, std::size_t stop,
                                 int step) {
  const std::size_t n = curve.points.size();
  std::vector<std::size_t> out{start};
  std::size_t i = start;
  while (i != stop) {
    i = (i + n + step) % n;
    out.push_back(i);
  }
  return out;
}

// Curve indices beyond `start` (moving by `step`, `start` excluded) until
// `min_length` is covered, the curve ends, or `max_edges` edges are taken.
std::vector<std::size_t> walk_beyond(const BoundaryCurve& curve, std::size_t start, int step,
                                     double min_length, std::size_t max_edges) {
  const std::size_t n = curve.points.size();
  std::vector<std::size_t> out;
  double length = 0.0;
  std::size_t i = start;
  while (length < min_length && out.size() < max_edges) {
    if (!curve.closed && ((step < 0 && i == 0) || (step > 0 && i + 1 == n))) break;
    const std::size_t next = (i + n + step) % n;
    length += (curve.points[next] - curve.points[i]).norm();
    out.push_back(next);
    i = next;
  }
  return out;
}

// How far a way round the curve strays from the line: its length-weighted
// distance to it, roughly the area between the two.
double distance_to_line(const BoundaryCurve& curve, const std::vector<std::size_t>& path,
                        const std::vector<Vec3>& line) {
  double cost = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Vec3& a = curve.points[path[k - 1]];
    const Vec3& b = curve.points[path[k]];
    cost += (b - a).norm() * std::sqrt(polyline_distance_squared(0.5 * (a + b), line, false));
  }
  return cost;
}

double path_length(const BoundaryCurve& curve, const std::vector<std::size_t>& path) {
  double length = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    length += (curve.points[path[k]] - curve.points[path[k - 1]]).norm();
  }
  return length;
}

std::uint64_t edge_key(VertexId a, VertexId b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

struct LeafEdge {
  NodeId leaf;
  int edge;
};

// Leaves of `region` holding the given edges (forest vertex pairs), with the
// edge index in each: node ids survive refinement, so these locate the edges'
// pieces afterwards.
std::vector<LeafEdge> region_side_edges(const SubdivisionForest& forest, Material region,
                                        const std::unordered_set<std::uint64_t>& edges) {
  std::vector<LeafEdge> out;
  for (NodeId id = 0; id < forest.node_capacity(); ++id) {
    const ForestNode& n = forest.node(id);
    if (!n.alive || !n.is_leaf() || n.material != region) continue;
    for (int j = 0; j < 3; ++j) {
      if (edges.count(edge_key(n.v[j], n.v[(j + 1) % 3]))) out.push_back({id, j});
    }
  }
  return out;
}

// The leaf edges that edge `edge` of node `id` has been bisected into. With
// split vertex s the children are (v[s], v[s+1], M) and (M, v[s+2], v[s]):
// parent edge s is child 0's edge 0, edge s+1 is child 0's edge 1 followed by
// child 1's edge 0, and edge s+2 is child 1's edge 1.
void collect_pieces(const SubdivisionForest& forest, NodeId id, int edge,
                    std::vector<LeafEdge>& out) {
  const ForestNode& n = forest.node(id);
  if (n.is_leaf()) {
    out.push_back({id, edge});
    return;
  }
  const int s = n.split_vertex;
  if (edge == s) {
    collect_pieces(forest, n.first_child, 0, out);
  } else if (edge == (s + 1) % 3) {
    collect_pieces(forest, n.first_child, 1, out);
    collect_pieces(forest, n.first_child + 1, 0, out);
  } else {
    collect_pieces(forest, n.first_child + 1, 1, out);
  }
}

// What the band around the line says about a leaf.
enum Side : std::uint8_t { kOffBand = 0, kRegionSide = 1, kOtherSide = 2 };

struct BandLeaf {
  double distance_squared = std::numeric_limits<double>::infinity();
  std::size_t segment = 0;
  double t = 0.0;
};

struct Band {
  std::vector<std::uint8_t> side;   // per node: Side
  std::vector<std::uint8_t> votes;  // per node: the leaf's closest line point is not an end
  std::vector<NodeId> leaves;       // band leaves, ascending
};

// Classifies the leaves whose centroid lies within `radius` of the line by the
// side of the line it is on, measured in the leaf's plane. Leaves past the
// line's ends are classified as if the line went on straight, so that the
// discrete line runs into the boundary instead of stopping short of it.
Band classify_band(const SubdivisionForest& forest, const TriangleBvh& surface,
                   const std::vector<Vec3>& line, double radius, bool region_left) {
  std::unordered_map<NodeId, BandLeaf> nearest;
  std::vector<std::uint32_t> roots;
  std::vector<NodeId> candidates;
  const std::size_t segments = line.size() - 1;
  for (std::size_t s = 0; s < segments; ++s) {
    const Capsule capsule{line[s], line[s + 1], radius};
    roots.clear();
    candidates.clear();
    surface.overlapping(capsule.bounds(), roots);
    collect_leaves(forest, capsule, roots, candidates);
    for (const NodeId leaf : candidates) {
      const auto c = forest.corners(leaf);
      double t = 0.0;
      const double d2 =
          point_segment_distance_squared((c[0] + c[1] + c[2]) / 3.0, line[s], line[s + 1], &t);
      BandLeaf& b = nearest[leaf];
      if (d2 < b.distance_squared) b = {d2, s, t};
    }
  }
  Band band;
  band.side.assign(forest.node_capacity(), kOffBand);
  band.votes.assign(forest.node_capacity(), 0);
  const auto direction = [&](std::size_t s) { return (line[s + 1] - line[s]).normalized(); };
  for (const auto& [leaf, b] : nearest) {
    if (b.distance_squared > radius * radius) continue;
    // At a shared vertex the mean of both directions keeps the outer side of
    // a bend on the correct side.
    Vec3 tangent = direction(b.segment);
    if (b.t == 0.0 && b.segment > 0) tangent += direction(b.segment - 1);
    if (b.t == 1.0 && b.segment + 1 < segments) tangent += direction(b.segment + 1);
    const Vec3 q = line[b.segment] + b.t * (line[b.segment + 1] - line[b.segment]);
    const auto c = forest.corners(leaf);
    const Vec3 offset = (c[0] + c[1] + c[2]) / 3.0 - q;
    const bool left = offset.dot(forest.normal(leaf).cross(tangent)) >= 0.0;
    band.side[leaf] = left == region_left ? kRegionSide : kOtherSide;
    const bool at_end = (b.segment == 0 && b.t == 0.0) || (b.segment + 1 == segments && b.t == 1.0);
    band.votes[leaf] = at_end ? 0 : 1;
    band.leaves.push_back(leaf);
  }
  std::sort(band.leaves.begin(), band.leaves.end());
  return band;
}

// Marks bit j of `mask[leaf]` for each given leaf edge and the same edge in
// the leaf across it.
void mark_barrier(const SubdivisionForest& forest, const std::vector<LeafEdge>& edges,
                  std::vector<std::uint8_t>& mask) {
  for (const LeafEdge& e : edges) {
    const ForestNode& n = forest.node(e.leaf);
    mask[e.leaf] |= static_cast<std::uint8_t>(1u << e.edge);
    const NodeId across = n.neighbor[e.edge];
    if (across == kNone) continue;
    const VertexId a = n.v[e.edge], b = n.v[(e.edge + 1) % 3];
    const ForestNode& o = forest.node(across);
    for (int k = 0; k < 3; ++k) {
      if (edge_key(o.v[k], o.v[(k + 1) % 3]) == edge_key(a, b)) {
        mask[across] |= static_cast<std::uint8_t>(1u << k);
      }
    }
  }
}

struct Component {
  std::size_t begin = 0, end = 0;  // range in the member list
  std::size_t agree = 0, disagree = 0, region_side = 0, other_side = 0;
};

// Floods the leaf adjacency from every band leaf without crossing the
// barrier (the boundary stretch) or the line (adjacent band leaves on
// opposite sides). A component enclosed by stretch and line is one where the
// band says the material should change; elsewhere the band agrees with it.
std::vector<Component> flood_components(const SubdivisionForest& forest, const Band& band,
                                        const std::vector<std::uint8_t>& barrier, Material region,
                                        std::vector<NodeId>& members) {
  std::vector<Component> components;
  std::vector<std::uint8_t> visited(forest.node_capacity(), 0);
  std::vector<NodeId> stack;
  for (const NodeId seed : band.leaves) {
    if (visited[seed]) continue;
    Component c;
    c.begin = members.size();
    visited[seed] = 1;
    stack.push_back(seed);
    while (!stack.empty()) {
      const NodeId id = stack.back();
      stack.pop_back();
      members.push_back(id);
      const ForestNode& n = forest.node(id);
      const std::uint8_t side = band.side[id];
      if (side != kOffBand && band.votes[id]) {
        const bool in_region = n.material == region;
        ++((side == kRegionSide) == in_region ? c.agree : c.disagree);
        ++(side == kRegionSide ? c.region_side : c.other_side);
      }
      for (int j = 0; j < 3; ++j) {
        const NodeId next = n.neighbor[j];
        if (next == kNone || visited[next] || (barrier[id] >> j) & 1) continue;
        const std::uint8_t next_side = band.side[next];
        if (side != kOffBand && next_side != kOffBand && side != next_side) continue;
        visited[next] = 1;
        stack.push_back(next);
      }
    }
    c.end = members.size();
    components.push_back(c);
  }
  return components;
}

// Everything about the stretch decided before the forest is touched.
struct StretchPlan {
  std::vector<Vec3> cut;                // P_from, the line, P_to; on the surface
  std::vector<VertexId> barrier_edges;  // forest vertex pairs, flattened
  bool region_left = false;             // region on the left of the stretch (and of the line)
  Material other = 0;
  double length = 0.0;
};

StretchPlan plan_stretch(const SubdivisionForest& forest, const TriangleBvh& surface,
                         const TrimRequest& request, const TrimOptions& options) {
  const double d = options.max_edge_length;
  const double snap = options.snap_factor * d;
  std::vector<Vec3> line = snap_line(surface, request.line, snap);

  const BoundaryPatch patch = boundary_patch(forest, request.region);
  const std::vector<BoundaryCurve> curves = trace_boundaries(patch.leaves);
  const BoundaryCurve& curve = pick_curve(curves, request, snap);
  const std::size_t from = nearest_vertex(curve, request.from);
  const std::size_t to = nearest_vertex(curve, request.to);
  if (from == to) {
    throw InvalidInputError("trim: from " + format_point(request.from) + " and to " +
                            format_point(request.to) + " mark the same boundary point " +
                            format_point(curve.points[from]));
  }
  const Vec3& p_from = curve.points[from];
  const Vec3& p_to = curve.points[to];
  // A line drawn from `to` to `from` means the same thing.
  if ((line.front() - p_from).norm() + (line.back() - p_to).norm() >
      (line.front() - p_to).norm() + (line.back() - p_from).norm()) {
    std::reverse(line.begin(), line.end());
  }
  std::vector<Vec3> cut{p_from};
  const double duplicate = 1e-9 * d;
  for (const Vec3& p : line) {
    if ((p - cut.back()).norm() > duplicate) cut.push_back(p);
  }
  if ((p_to - cut.back()).norm() > duplicate)
    cut.push_back(p_to);
  else
    cut.back() = p_to;

  // Of the two ways round a closed curve, the one nearer the line.
  int step = from < to ? 1 : -1;
  std::vector<std::size_t> path = walk_to(curve, from, to, step);
  if (curve.closed) {
    std::vector<std::size_t> other_way = walk_to(curve, from, to, -step);
    if (distance_to_line(curve, other_way, cut) < distance_to_line(curve, path, cut)) {
      path.swap(other_way);
      step = -step;
    }
  }

  StretchPlan plan;
  plan.region_left = (step > 0) == (curve.left == request.region);
  plan.other = curve.left == request.region ? curve.right : curve.left;
  plan.length = path_length(curve, path);
  // The stretch's barrier runs on a little past both ends so that the line,
  // which reaches the boundary only to within a leaf, always meets it.
  const double overshoot = (options.refine_factor + 1.0) * d;
  const std::size_t spare = curve.points.size() - (path.size() - 1);
  std::vector<std::size_t> before = walk_beyond(curve, from, -step, overshoot, spare);
  std::vector<std::size_t> all(before.rbegin(), before.rend());
  all.insert(all.end(), path.begin(), path.end());
  const std::vector<std::size_t> after =
      walk_beyond(curve, to, step, overshoot, spare - before.size());
  all.insert(all.end(), after.begin(), after.end());

  const std::vector<VertexId>& ids = patch.forest_vertex;
  for (std::size_t k = 1; k < all.size(); ++k) {
    plan.barrier_edges.push_back(ids[curve.vertices[all[k - 1]]]);
    plan.barrier_edges.push_back(ids[curve.vertices[all[k]]]);
  }
  ProjectionOptions projection;
  projection.tolerance = 0.1 * d;
  // Projection can bring neighbours together; a zero-length segment has no side.
  for (const Vec3& p : project_onto_surface(surface, cut, false, projection).points) {
    if (plan.cut.empty() || (p - plan.cut.back()).norm() > duplicate) plan.cut.push_back(p);
  }
  return plan;
}

std::size_t refine_along(SubdivisionForest& forest, const TriangleBvh& surface,
                         const std::vector<Vec3>& cut, double radius, double max_edge_length) {
  const std::size_t before = forest.leaf_count();
  RefineOptions refine;
  refine.max_edge_length = max_edge_length;
  std::vector<std::uint32_t> roots;
  for (std::size_t s = 0; s + 1 < cut.size(); ++s) {
    const Capsule capsule{cut[s], cut[s + 1], radius};
    roots.clear();
    surface.overlapping(capsule.bounds(), roots);
    refine_region(forest, capsule, roots, refine);
    refine.already_refined = capsule;
  }
  return forest.leaf_count() - before;
}

}  // namespace

TrimResult trim_boundary(SubdivisionForest& forest, const TriangleBvh& surface,
                         const TrimRequest& request, const TrimOptions& options) {
  validate(request, options);
  const StretchPlan plan = plan_stretch(forest, surface, request, options);
  const double d = options.max_edge_length;

  // Locate the stretch's edges before refinement: refinement keeps node ids
  // and only splits the edges, so their pieces are found by descending.
  std::unordered_set<std::uint64_t> wanted;
  for (std::size_t k = 0; k < plan.barrier_edges.size(); k += 2) {
    wanted.insert(edge_key(plan.barrier_edges[k], plan.barrier_edges[k + 1]));
  }
  const std::vector<LeafEdge> coarse = region_side_edges(forest, request.region, wanted);

  TrimResult result;
  result.other = plan.other;
  result.stretch_length = plan.length;
  result.leaves_added = refine_along(forest, surface, plan.cut, options.refine_factor * d, d);

  std::vector<LeafEdge> pieces;
  for (const LeafEdge& e : coarse) collect_pieces(forest, e.leaf, e.edge, pieces);
  std::vector<std::uint8_t> barrier(forest.node_capacity(), 0);
  mark_barrier(forest, pieces, barrier);

  // Band leaves are refined (their centroids lie inside the refined capsules),
  // so neighbouring centroids are under a leaf apart and any step across the
  // line joins two band leaves on opposite sides.
  const Band band =
      classify_band(forest, surface, plan.cut, 0.75 * options.refine_factor * d, plan.region_left);
  std::vector<NodeId> members;
  const std::vector<Component> components =
      flood_components(forest, band, barrier, request.region, members);
  for (const Component& c : components) {
    if (c.disagree <= c.agree) continue;
    const bool extend = c.region_side >= c.other_side;
    for (std::size_t k = c.begin; k < c.end; ++k) {
      const NodeId leaf = members[k];
      const Material m = forest.node(leaf).material;
      if (extend && m != request.region) {
        forest.set_material(leaf, request.region);
        ++result.extended;
      } else if (!extend && m == request.region) {
        forest.set_material(leaf, plan.other);
        ++result.trimmed;
      }
    }
  }
  return result;
}

}  // namespace shotpaint
