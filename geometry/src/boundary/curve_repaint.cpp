#include "shotpaint/geometry/boundary/curve_repaint.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "curve_repaint_split.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"
#include "shotpaint/geometry/primitive_distance.h"

namespace shotpaint {
namespace {

using repaint_detail::CutPlan;
using repaint_detail::edge_key;
using repaint_detail::has;
using repaint_detail::high;
using repaint_detail::low;
using repaint_detail::pair_key;
using repaint_detail::VertexFans;
using repaint_detail::where;

// One curve segment is halved at most this often while it is followed from
// triangle to triangle; 48 halvings take any segment below rounding.
constexpr int kMaxDepth = 48;
// The neighbourhood searched for a curve starts this many triangle rings
// around its traced staircase and doubles up to the limit.
constexpr int kFirstRings = 3;
constexpr int kMaxRings = 192;

// The leaf triangles within some rings of a curve's traced staircase, with
// their own BVH: locating a smooth curve then costs what its neighbourhood
// costs, however large the mesh.
class Neighbourhood {
 public:
  struct Hit {
    std::uint32_t triangle = 0;
    Vec3 point = Vec3::Zero();
    double distance = std::numeric_limits<double>::infinity();
    bool outer = false;  // on the last ring: the true closest point may lie beyond
  };

  Neighbourhood(const TriangleMesh& mesh, const VertexFans& fans,
                const std::vector<std::uint32_t>& seeds, int rings) {
    std::unordered_map<std::uint32_t, std::uint32_t> local;
    std::unordered_set<std::uint32_t> taken;
    std::vector<std::uint32_t> frontier;
    auto local_vertex = [&](std::uint32_t v) {
      const auto [it, fresh] =
          local.emplace(v, static_cast<std::uint32_t>(local_.positions.size()));
      if (fresh) {
        local_.positions.push_back(mesh.positions[v]);
        frontier.push_back(v);
      }
      return it->second;
    };
    for (const std::uint32_t v : seeds) local_vertex(v);
    for (int ring = 0; ring < rings && !frontier.empty(); ++ring) {
      const std::vector<std::uint32_t> current = std::move(frontier);
      frontier.clear();
      for (const std::uint32_t v : current) {
        for (const std::uint32_t t : fans.of(v)) {
          if (!taken.insert(t).second) continue;
          const Tri& tri = mesh.triangles[t];
          local_.triangles.push_back(
              {local_vertex(tri[0]), local_vertex(tri[1]), local_vertex(tri[2])});
          global_.push_back(t);
          outer_.push_back(ring == rings - 1);
        }
      }
    }
    complete_ = frontier.empty();
    if (!local_.triangles.empty()) bvh_ = std::make_unique<TriangleBvh>(local_);
  }

  // Nothing left to grow into: the curve's whole connected piece is here.
  bool complete() const { return complete_; }

  Hit closest(const Vec3& p) const {
    Hit hit;
    if (!bvh_) return hit;
    const SurfaceHit h = bvh_->closest_point(p);
    if (!h.found()) return hit;
    hit.triangle = global_[h.triangle];
    hit.point = h.point;
    hit.distance = h.distance;
    hit.outer = !complete_ && outer_[h.triangle];
    return hit;
  }

 private:
  TriangleMesh local_;
  std::vector<std::uint32_t> global_;
  std::vector<std::uint8_t> outer_;
  bool complete_ = false;
  std::unique_ptr<TriangleBvh> bvh_;
};

// Where a point of a curve's path sits on the input mesh.
enum class Feature : std::uint8_t { kVertex, kEdge, kFace };
struct Site {
  Feature feature = Feature::kVertex;
  std::uint32_t a = 0;   // kVertex: the vertex; kEdge: the smaller end; kFace: the triangle
  std::uint32_t b = 0;   // kEdge: the larger end
  std::uint32_t id = 0;  // the output vertex
};

struct Sides {
  Material left = 0;
  Material right = 0;
};

// Collects every curve's path over the input mesh (cut points on edges and
// inside triangles, and the curve pieces between them), then cuts the
// touched triangles and repaints in one go, so curves sharing triangles or
// ends are handled together.
class Repainter {
 public:
  Repainter(const LeafMesh& leaves, const RepaintOptions& options);
  void add(const SmoothBoundary& curve, std::size_t index);
  RepaintResult finish();

 private:
  struct AlongEdge {  // a curve piece lying on a mesh edge
    std::uint64_t edge;
    std::uint32_t from, to;
    Sides sides;
  };

  double snap_for(double length) const {
    return std::max(snap_, options_.edge_snap_fraction * length);
  }
  const Vec3& position(std::uint32_t id) const {
    return id < in_.mesh.positions.size() ? in_.mesh.positions[id]
                                          : plan_.added[id - in_.mesh.positions.size()];
  }
  std::uint32_t new_vertex(const Vec3& p) {
    plan_.added.push_back(p);
    return static_cast<std::uint32_t>(in_.mesh.positions.size() + plan_.added.size() - 1);
  }
  Site site_on_triangle(std::uint32_t t, const Vec3& point);
  Site site_on_edge(std::uint32_t a, std::uint32_t b, double along);
  std::vector<std::uint32_t> triangles_of(const Site& s) const;
  Vec3 triangle_normal(const Tri& t) const {
    return (position(t[1]) - position(t[0])).cross(position(t[2]) - position(t[0])).normalized();
  }
  bool edge_between(std::uint32_t v, std::uint32_t w) const;
  std::optional<std::uint64_t> common_edge(const Site& x, const Site& y) const;
  std::vector<Site> locate(const SmoothBoundary& curve, std::size_t index,
                           std::unique_ptr<Neighbourhood>& near);
  void follow(const Site& x, const Site& y, const Neighbourhood& near, Sides sides, int depth,
              std::size_t index);
  void mark(std::uint32_t from, std::uint32_t to, Sides sides);

  const LeafMesh& in_;
  RepaintOptions options_;
  VertexFans fans_;
  double snap_ = 0.0;
  double surface_tolerance_ = 0.0;
  CutPlan plan_;
  std::vector<AlongEdge> along_;
};

void check_fraction(double value, const char* what, bool zero_allowed) {
  if (!std::isfinite(value) || value < 0.0 || (!zero_allowed && value == 0.0) || value >= 0.25) {
    throw InvalidInputError(std::string("repaint_to_curves: ") + what + " must be in " +
                            (zero_allowed ? "[0" : "(0") + ", 0.25), got " + std::to_string(value));
  }
}

void validate(const LeafMesh& leaves, const RepaintOptions& options) {
  check_fraction(options.snap_fraction, "snap_fraction", true);
  check_fraction(options.edge_snap_fraction, "edge_snap_fraction", true);
  check_fraction(options.surface_fraction, "surface_fraction", false);
  const auto& tris = leaves.mesh.triangles;
  if (leaves.materials.size() != tris.size() || leaves.base_of.size() != tris.size()) {
    throw InvalidInputError("repaint_to_curves: " + std::to_string(tris.size()) +
                            " triangles but " + std::to_string(leaves.materials.size()) +
                            " materials and " + std::to_string(leaves.base_of.size()) +
                            " base indices");
  }
  const std::size_t vertices = leaves.mesh.positions.size();
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const Tri& tri = tris[t];
    if (tri[0] >= vertices || tri[1] >= vertices || tri[2] >= vertices || tri[0] == tri[1] ||
        tri[1] == tri[2] || tri[2] == tri[0]) {
      throw InvalidInputError("repaint_to_curves: triangle " + std::to_string(t) + " (" +
                              std::to_string(tri[0]) + ", " + std::to_string(tri[1]) + ", " +
                              std::to_string(tri[2]) + ") is not a triangle of the " +
                              std::to_string(vertices) + " vertices");
    }
  }
  if (!(bounding_box(leaves.mesh).diagonal() > 0.0)) {
    throw InvalidInputError("repaint_to_curves: the mesh has no extent");
  }
}

Repainter::Repainter(const LeafMesh& leaves, const RepaintOptions& options)
    : in_(leaves), options_(options), fans_(leaves.mesh) {
  const double diagonal = bounding_box(leaves.mesh).diagonal();
  snap_ = options.snap_fraction * diagonal;
  surface_tolerance_ = options.surface_fraction * diagonal;
}

Site Repainter::site_on_triangle(std::uint32_t t, const Vec3& point) {
  const Tri& tri = in_.mesh.triangles[t];
  const Vec3 corner[3] = {position(tri[0]), position(tri[1]), position(tri[2])};
  const double longest = std::max({(corner[1] - corner[0]).norm(), (corner[2] - corner[1]).norm(),
                                   (corner[0] - corner[2]).norm()});
  const double snap = snap_for(longest);
  for (int j = 0; j < 3; ++j) {
    if ((point - corner[j]).norm() <= snap) return Site{Feature::kVertex, tri[j], 0, tri[j]};
  }
  for (int j = 0; j < 3; ++j) {
    const Vec3& a = corner[j];
    const Vec3 d = corner[(j + 1) % 3] - a;
    const double along = std::clamp((point - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    if ((point - (a + along * d)).norm() <= snap)
      return site_on_edge(tri[j], tri[(j + 1) % 3], along);
  }
  CutPlan::Cut& cut = plan_.cuts[t];
  for (const std::uint32_t id : cut.interior) {
    if ((position(id) - point).norm() <= snap) return Site{Feature::kFace, t, 0, id};
  }
  const std::uint32_t id = new_vertex(point);
  cut.interior.push_back(id);
  return Site{Feature::kFace, t, 0, id};
}

// Cut points on an edge are shared by both its triangles; they sit exactly on
// the edge so that each triangle's pieces tile it.
Site Repainter::site_on_edge(std::uint32_t a, std::uint32_t b, double along) {
  const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
  const double t = a < b ? along : 1.0 - along;
  const Vec3 p = position(lo), q = position(hi);
  const Vec3 x = p + t * (q - p);
  const double snap = snap_for((q - p).norm());
  if ((x - p).norm() <= snap) return Site{Feature::kVertex, lo, 0, lo};
  if ((x - q).norm() <= snap) return Site{Feature::kVertex, hi, 0, hi};
  auto& points = plan_.edge_points[pair_key(lo, hi)];
  for (const auto& [u, id] : points) {
    if ((position(id) - x).norm() <= snap) return Site{Feature::kEdge, lo, hi, id};
  }
  const std::uint32_t id = new_vertex(x);
  points.emplace_back(t, id);
  return Site{Feature::kEdge, lo, hi, id};
}

std::vector<std::uint32_t> Repainter::triangles_of(const Site& s) const {
  switch (s.feature) {
    case Feature::kVertex: {
      const auto fan = fans_.of(s.a);
      return {fan.begin(), fan.end()};
    }
    case Feature::kEdge: {
      std::vector<std::uint32_t> out;
      for (const std::uint32_t t : fans_.of(s.a)) {
        if (has(in_.mesh.triangles[t], s.b)) out.push_back(t);
      }
      return out;
    }
    case Feature::kFace:
      break;
  }
  return {s.a};
}

bool Repainter::edge_between(std::uint32_t v, std::uint32_t w) const {
  const auto fan = fans_.of(v);
  return std::any_of(fan.begin(), fan.end(),
                     [&](std::uint32_t t) { return has(in_.mesh.triangles[t], w); });
}

// The mesh edge both sites lie on, if any: the curve runs along it there.
std::optional<std::uint64_t> Repainter::common_edge(const Site& x, const Site& y) const {
  if (x.feature == Feature::kFace || y.feature == Feature::kFace) return std::nullopt;
  if (x.feature == Feature::kVertex && y.feature == Feature::kVertex) {
    if (edge_between(x.a, y.a)) return edge_key(x.a, y.a);
    return std::nullopt;
  }
  if (x.feature == Feature::kEdge && y.feature == Feature::kEdge) {
    if (x.a == y.a && x.b == y.b) return pair_key(x.a, x.b);
    return std::nullopt;
  }
  const Site& v = x.feature == Feature::kVertex ? x : y;
  const Site& e = x.feature == Feature::kVertex ? y : x;
  if (v.a == e.a || v.a == e.b) return pair_key(e.a, e.b);
  return std::nullopt;
}

std::vector<Site> Repainter::locate(const SmoothBoundary& curve, std::size_t index,
                                    std::unique_ptr<Neighbourhood>& near) {
  const std::string name = "repaint_to_curves: curve " + std::to_string(index);
  const BoundaryCurve& traced = curve.traced;
  if (curve.points.size() < (traced.closed ? 3u : 2u)) {
    throw InvalidInputError(name + " has only " + std::to_string(curve.points.size()) + " points");
  }
  if (traced.left == traced.right || traced.left >= kMaterialCount ||
      traced.right >= kMaterialCount) {
    throw InvalidInputError(name + " separates materials " + std::to_string(traced.left) + " and " +
                            std::to_string(traced.right));
  }
  if (traced.vertices.empty()) throw InvalidInputError(name + " has no traced vertices");
  for (const std::uint32_t v : traced.vertices) {
    if (v >= in_.mesh.positions.size()) {
      throw InvalidInputError(name + " names vertex " + std::to_string(v) + " of " +
                              std::to_string(in_.mesh.positions.size()));
    }
  }
  std::vector<Neighbourhood::Hit> hits;
  for (int rings = kFirstRings;; rings *= 2) {
    near = std::make_unique<Neighbourhood>(in_.mesh, fans_, traced.vertices, rings);
    const bool can_grow = !near->complete() && rings < kMaxRings;
    hits.clear();
    for (std::size_t i = 0; i < curve.points.size(); ++i) {
      const Vec3& p = curve.points[i];
      if (!p.allFinite())
        throw InvalidInputError(name + ": point " + std::to_string(i) + " is not finite");
      const Neighbourhood::Hit hit = near->closest(p);
      if (can_grow && (hit.outer || hit.distance > surface_tolerance_)) break;
      if (hit.distance > surface_tolerance_) {
        throw InvalidInputError(name + ": point " + std::to_string(i) + " " + where(p) + " lies " +
                                std::to_string(hit.distance) + " from the surface (at most " +
                                std::to_string(surface_tolerance_) + " allowed)");
      }
      hits.push_back(hit);
    }
    if (hits.size() == curve.points.size()) break;
  }
  std::vector<Site> sites;
  sites.reserve(hits.size());
  for (const Neighbourhood::Hit& hit : hits)
    sites.push_back(site_on_triangle(hit.triangle, hit.point));
  return sites;
}

void Repainter::mark(std::uint32_t from, std::uint32_t to, Sides sides) {
  const auto forward = plan_.left_of.find(pair_key(from, to));
  if (forward == plan_.left_of.end()) {
    plan_.left_of.emplace(pair_key(from, to), sides.left);
    plan_.left_of.emplace(pair_key(to, from), sides.right);
    return;
  }
  Material& left = forward->second;
  Material& right = plan_.left_of.at(pair_key(to, from));
  // Two curves along one edge enclose a strip of no width (smoothing has put
  // both sides of a one-leaf strip on the same line): its material drops out.
  if (right == sides.left) {
    right = sides.right;
  } else if (left == sides.right) {
    left = sides.left;
  } else if (left != sides.left || right != sides.right) {
    throw InvalidInputError("repaint_to_curves: two curves run along " + where(position(from)) +
                            " - " + where(position(to)) + " with different materials beside");
  }
}

// Follows the segment x -> y over the surface: within one triangle it is a
// chord; across an edge between neighbouring triangles it is cut where it
// passes the edge; farther apart, it is halved at a surface point.
void Repainter::follow(const Site& x, const Site& y, const Neighbourhood& near, Sides sides,
                       int depth, std::size_t index) {
  if (x.id == y.id) return;
  if (const auto edge = common_edge(x, y)) {
    along_.push_back(AlongEdge{*edge, x.id, y.id, sides});
    return;
  }
  const std::vector<std::uint32_t> tx = triangles_of(x), ty = triangles_of(y);
  for (const std::uint32_t t : tx) {
    if (std::find(ty.begin(), ty.end(), t) == ty.end()) continue;
    plan_.cuts[t].chords.push_back({x.id, y.id});
    mark(x.id, y.id, sides);
    return;
  }
  if (depth >= kMaxDepth) {
    throw InvalidInputError("repaint_to_curves: curve " + std::to_string(index) +
                            " cannot be followed across the mesh near " + where(position(x.id)));
  }
  const Vec3 p = position(x.id), d = position(y.id) - p;
  std::optional<std::array<std::uint32_t, 2>> best_edge;
  double best_gap = std::numeric_limits<double>::infinity(), best_along = 0.0;
  for (const std::uint32_t t : tx) {
    for (const std::uint32_t u : ty) {
      const Tri &a = in_.mesh.triangles[t], &b = in_.mesh.triangles[u];
      std::uint32_t shared[3], n = 0;
      for (const std::uint32_t v : a) {
        if (has(b, v)) shared[n++] = v;
      }
      if (n != 2) continue;
      // The edge meets the plane through the segment along the two
      // triangles' mean normal there (on a flat patch: the segment itself).
      const Vec3 q = position(shared[0]), e = position(shared[1]) - q;
      const Vec3 cut_normal = d.cross(triangle_normal(a) + triangle_normal(b));
      const double across = e.dot(cut_normal);
      if (!(std::abs(across) > 1e-12 * e.norm() * cut_normal.norm())) continue;
      // Passing beyond the edge's ends, the segment crosses a third triangle
      // there: halving finds it.
      const double tau = (p - q).dot(cut_normal) / across;
      if (!(tau >= 0.0 && tau <= 1.0)) continue;
      const double gap = point_segment_distance_squared(q + tau * e, p, p + d);
      if (gap < best_gap) {
        best_gap = gap;
        best_edge = {shared[0], shared[1]};
        best_along = tau;
      }
    }
  }
  if (best_edge) {
    const Site cross = site_on_edge((*best_edge)[0], (*best_edge)[1], best_along);
    if (cross.id != x.id && cross.id != y.id) {
      follow(x, cross, near, sides, depth + 1, index);
      follow(cross, y, near, sides, depth + 1, index);
      return;
    }
  }
  const Neighbourhood::Hit hit = near.closest(p + 0.5 * d);
  if (!(hit.distance <= 0.5 * d.norm() + surface_tolerance_)) {
    throw InvalidInputError("repaint_to_curves: curve " + std::to_string(index) +
                            " leaves the surface near " + where(p + 0.5 * d));
  }
  const Site middle = site_on_triangle(hit.triangle, hit.point);
  follow(x, middle, near, sides, depth + 1, index);
  follow(middle, y, near, sides, depth + 1, index);
}

void Repainter::add(const SmoothBoundary& curve, std::size_t index) {
  std::unique_ptr<Neighbourhood> near;
  const std::vector<Site> sites = locate(curve, index, near);
  const Sides sides{curve.traced.left, curve.traced.right};
  const std::size_t n = sites.size();
  const std::size_t segments = curve.traced.closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    follow(sites[i], sites[(i + 1) % n], *near, sides, 0, index);
  }
}

RepaintResult Repainter::finish() {
  for (auto& [key, points] : plan_.edge_points) std::sort(points.begin(), points.end());
  // A curve piece along an edge is marked on each stretch between the edge's
  // cut points, which other curves may have added after it was found.
  for (const AlongEdge& e : along_) {
    const std::vector<std::uint32_t> order = plan_.ordered_edge_points(high(e.edge), low(e.edge));
    const auto i = std::find(order.begin(), order.end(), e.from) - order.begin();
    const auto j = std::find(order.begin(), order.end(), e.to) - order.begin();
    if (i == std::ssize(order) || j == std::ssize(order)) {
      throw std::logic_error("repaint_to_curves: a piece along an edge lost its ends");
    }
    const std::ptrdiff_t step = i < j ? 1 : -1;
    for (std::ptrdiff_t k = i; k != j; k += step) mark(order[k], order[k + step], e.sides);
  }

  return repaint_detail::cut_and_repaint(in_, fans_, plan_);
}

}  // namespace

RepaintResult repaint_to_curves(const LeafMesh& leaves, const std::vector<SmoothBoundary>& curves,
                                const RepaintOptions& options) {
  validate(leaves, options);
  Repainter repainter(leaves, options);
  for (std::size_t i = 0; i < curves.size(); ++i) repainter.add(curves[i], i);
  return repainter.finish();
}

}  // namespace shotpaint
