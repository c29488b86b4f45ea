// Edge flips and short-edge collapses on an OpenMesh copy of the mesh. Every
// edit is bounded by a conservative estimate of how far the surface moves
// (the vertical gap between the old and new patch over a common projection
// plane), and those bounds are accumulated per face so the total stays under
// the tolerance.
#include "shotpaint/geometry/preprocess.h"

#include <Eigen/Geometry>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

struct OmTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<OmTraits>;
using VH = OmMesh::VertexHandle;
using HH = OmMesh::HalfedgeHandle;
using EH = OmMesh::EdgeHandle;
using FH = OmMesh::FaceHandle;
using Vec2 = Eigen::Vector2d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kFeatureAngleDeg = 30.0;
// A collapse may leave triangles worse than the ones it removes only if they
// all stay above this angle; otherwise it must not lower the local minimum.
constexpr double kCollapseKeepAngleDeg = 20.0;
constexpr std::size_t kMaxDeviationSamples = 200000;

double to_deg(double rad) { return rad * 180.0 / kPi; }

Vec3 pos(const OmMesh& m, VH v) {
  const OmMesh::Point& p = m.point(v);
  return {p[0], p[1], p[2]};
}

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

double triangle_min_angle_deg(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 corner[3] = {a, b, c};
  double best = 180.0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 to_next = corner[(i + 1) % 3] - corner[i];
    const Vec3 to_prev = corner[(i + 2) % 3] - corner[i];
    if (to_next.squaredNorm() == 0.0 || to_prev.squaredNorm() == 0.0) return 0.0;
    best = std::min(best, to_deg(angle_between(to_next, to_prev)));
  }
  return best;
}

double mesh_min_angle_deg(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return 0.0;
  double best = 180.0;
  for (const Tri& t : mesh.triangles)
    best = std::min(best, triangle_min_angle_deg(mesh.positions[t[0]], mesh.positions[t[1]],
                                                 mesh.positions[t[2]]));
  return best;
}

double point_segment_distance_sq(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len_sq = ab.squaredNorm();
  const double t = len_sq > 0.0 ? std::clamp((p - a).dot(ab) / len_sq, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).squaredNorm();
}

// Closest point by Voronoi regions of the triangle's features.
double point_triangle_distance_sq(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.squaredNorm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.squaredNorm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return point_segment_distance_sq(p, a, b);
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return point_segment_distance_sq(p, a, c);
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) return point_segment_distance_sq(p, b, c);
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {  // degenerate triangle: its edges are all there is
    return std::min({point_segment_distance_sq(p, a, b), point_segment_distance_sq(p, a, c),
                     point_segment_distance_sq(p, b, c)});
  }
  return (p - (a + ab * (vb / sum) + ac * (vc / sum))).squaredNorm();
}

// Uniform grid of triangle bounding boxes for closest-distance queries; the
// kernel's BVH is not available here yet.
class TriangleGrid {
 public:
  explicit TriangleGrid(const TriangleMesh& mesh) : mesh_(mesh), stamp_(mesh.triangles.size(), 0) {
    Box3 box;
    double edge_sum = 0.0;
    for (const Tri& t : mesh.triangles) {
      for (int i = 0; i < 3; ++i) {
        box.extend(mesh.positions[t[i]]);
        edge_sum += (mesh.positions[t[i]] - mesh.positions[t[(i + 1) % 3]]).norm();
      }
    }
    const std::size_t n = std::max<std::size_t>(mesh.triangles.size(), 1);
    const Vec3 extent = (box.max - box.min).cwiseMax(0.0);
    cell_ = std::max({1.5 * edge_sum / (3.0 * n), extent.maxCoeff() / 200.0, 1e-300});
    for (;;) {
      double cells = 1.0;
      for (int a = 0; a < 3; ++a) {
        dims_[a] = std::max(1, static_cast<int>(std::ceil(extent[a] / cell_)));
        cells *= dims_[a];
      }
      if (cells <= 8.0 * n + 1000.0) break;
      cell_ *= 1.5;
    }
    origin_ = box.min;
    std::vector<std::uint32_t> counts(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2] + 1,
                                      0);
    for (int pass = 0; pass < 2; ++pass) {
      for (std::uint32_t ti = 0; ti < mesh.triangles.size(); ++ti) {
        const Tri& t = mesh.triangles[ti];
        Box3 tb;
        for (int i = 0; i < 3; ++i) tb.extend(mesh.positions[t[i]]);
        const auto lo = cell_of(tb.min), hi = cell_of(tb.max);
        for (int x = lo[0]; x <= hi[0]; ++x)
          for (int y = lo[1]; y <= hi[1]; ++y)
            for (int z = lo[2]; z <= hi[2]; ++z) {
              const std::size_t c = index(x, y, z);
              if (pass == 0)
                ++counts[c + 1];
              else
                items_[start_[c] + counts[c]++] = ti;
            }
      }
      if (pass == 0) {
        for (std::size_t c = 1; c < counts.size(); ++c) counts[c] += counts[c - 1];
        start_ = counts;
        items_.resize(start_.back());
        std::fill(counts.begin(), counts.end(), 0);
      }
    }
  }

  // Distance from p to the nearest triangle; rings of cells are searched
  // until no unvisited cell can hold anything closer.
  double distance(const Vec3& p) {
    if (mesh_.triangles.empty()) return std::numeric_limits<double>::infinity();
    ++epoch_;
    const auto c = cell_of(p);
    double best = std::numeric_limits<double>::infinity();
    const int max_ring = std::max({dims_[0], dims_[1], dims_[2]});
    for (int r = 0; r <= max_ring; ++r) {
      for (int x = std::max(0, c[0] - r); x <= std::min(dims_[0] - 1, c[0] + r); ++x)
        for (int y = std::max(0, c[1] - r); y <= std::min(dims_[1] - 1, c[1] + r); ++y)
          for (int z = std::max(0, c[2] - r); z <= std::min(dims_[2] - 1, c[2] + r); ++z) {
            if (std::max({std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2])}) != r)
              continue;
            const std::size_t cell = index(x, y, z);
            for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) {
              const std::uint32_t ti = items_[k];
              if (stamp_[ti] == epoch_) continue;
              stamp_[ti] = epoch_;
              const Tri& t = mesh_.triangles[ti];
              best = std::min(
                  best, point_triangle_distance_sq(p, mesh_.positions[t[0]], mesh_.positions[t[1]],
                                                   mesh_.positions[t[2]]));
            }
          }
      if (best <= (r * cell_) * (r * cell_)) break;
    }
    return std::sqrt(best);
  }

 private:
  std::array<int, 3> cell_of(const Vec3& p) const {
    std::array<int, 3> c{};
    for (int a = 0; a < 3; ++a) {
      const double f = std::floor((p[a] - origin_[a]) / cell_);
      c[a] = static_cast<int>(std::clamp(f, 0.0, static_cast<double>(dims_[a] - 1)));
    }
    return c;
  }
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x;
  }

  const TriangleMesh& mesh_;
  Vec3 origin_ = Vec3::Zero();
  double cell_ = 1.0;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<std::uint32_t> start_, items_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t epoch_ = 0;
};

// Largest distance from sample points of `from` (vertices, centroids, edge
// midpoints; thinned to a bounded count) to the surface of `to`.
double sampled_deviation(const TriangleMesh& from, const TriangleMesh& to) {
  TriangleGrid grid(to);
  const std::size_t stride = std::max<std::size_t>(
      1, (5 * from.triangles.size() + kMaxDeviationSamples - 1) / kMaxDeviationSamples);
  double worst = 0.0;
  for (std::size_t ti = 0; ti < from.triangles.size(); ti += stride) {
    const Vec3& a = from.positions[from.triangles[ti][0]];
    const Vec3& b = from.positions[from.triangles[ti][1]];
    const Vec3& c = from.positions[from.triangles[ti][2]];
    const Vec3 samples[] = {a, (a + b + c) / 3.0, 0.5 * (a + b), 0.5 * (b + c), 0.5 * (c + a)};
    for (const Vec3& s : samples) worst = std::max(worst, grid.distance(s));
  }
  return worst;
}

struct Frame {
  Vec3 u, v;
  Vec2 operator()(const Vec3& p) const { return {p.dot(u), p.dot(v)}; }
};

Frame frame_for(const Vec3& normal) {
  const Vec3 n = normal.normalized();
  const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = helper.cross(n).normalized();
  return {u, n.cross(u)};
}

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
double area2(const Vec2& a, const Vec2& b, const Vec2& c) { return cross2(b - a, c - a); }

// Parameters (s, t) where segments a0->a1 and b0->b1 cross strictly inside both.
std::optional<std::pair<double, double>> proper_crossing(const Vec2& a0, const Vec2& a1,
                                                         const Vec2& b0, const Vec2& b1) {
  const Vec2 r = a1 - a0, q = b1 - b0, w = b0 - a0;
  const double denom = cross2(r, q);
  if (std::abs(denom) <= 1e-14 * r.norm() * q.norm()) return std::nullopt;
  const double s = cross2(w, q) / denom, t = cross2(w, r) / denom;
  if (s <= 0.0 || s >= 1.0 || t <= 0.0 || t >= 1.0) return std::nullopt;
  return std::make_pair(s, t);
}

class OmErrorsSilenced {
 public:
  OmErrorsSilenced() : was_enabled_(omerr().is_enabled()) { omerr().disable(); }
  ~OmErrorsSilenced() {
    if (was_enabled_) omerr().enable();
  }
  OmErrorsSilenced(const OmErrorsSilenced&) = delete;
  OmErrorsSilenced& operator=(const OmErrorsSilenced&) = delete;

 private:
  bool was_enabled_;
};

void build_openmesh(const TriangleMesh& mesh, OmMesh& om) {
  om.request_vertex_status();
  om.request_edge_status();
  om.request_halfedge_status();
  om.request_face_status();
  std::vector<VH> handles;
  handles.reserve(mesh.positions.size());
  for (const Vec3& p : mesh.positions)
    handles.push_back(om.add_vertex(OmMesh::Point(p.x(), p.y(), p.z())));
  std::size_t refused = 0, first_refused = 0;
  OmErrorsSilenced silence;
  for (std::size_t ti = 0; ti < mesh.triangles.size(); ++ti) {
    const Tri& t = mesh.triangles[ti];
    if (!om.add_face(handles[t[0]], handles[t[1]], handles[t[2]]).is_valid()) {
      if (refused++ == 0) first_refused = ti;
    }
  }
  if (refused > 0) {
    throw TopologyError(
        "preprocess_mesh: the mesh is non-manifold (" + std::to_string(refused) + " of " +
        std::to_string(mesh.triangles.size()) +
        " triangles refused by OpenMesh, first is triangle " + std::to_string(first_refused) +
        ": an edge with more than two triangles, inconsistent orientation or a vertex joining "
        "separate fans); preprocess can't run on it");
  }
}

TriangleMesh extract(const OmMesh& om) {
  TriangleMesh out;
  out.positions.reserve(om.n_vertices());
  for (VH v : om.vertices()) out.positions.push_back(pos(om, v));
  out.triangles.reserve(om.n_faces());
  for (FH f : om.faces()) {
    Tri t{};
    int i = 0;
    for (VH v : om.fv_range(f)) t[i++] = static_cast<std::uint32_t>(v.idx());
    out.triangles.push_back(t);
  }
  return out;
}

void validate(const TriangleMesh& mesh, const PreprocessOptions& options) {
  auto bad_option = [](const char* name) {
    throw InvalidInputError(std::string("preprocess_mesh: option ") + name +
                            " must be finite and >= 0");
  };
  if (!std::isfinite(options.surface_tolerance) || options.surface_tolerance < 0.0)
    bad_option("surface_tolerance");
  if (!std::isfinite(options.short_edge_fraction) || options.short_edge_fraction < 0.0)
    bad_option("short_edge_fraction");
  if (!std::isfinite(options.min_angle_gain_deg) || options.min_angle_gain_deg < 0.0)
    bad_option("min_angle_gain_deg");
  if (options.max_passes < 0) bad_option("max_passes");
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    if (!mesh.positions[i].allFinite())
      throw InvalidInputError("preprocess_mesh: vertex " + std::to_string(i) +
                              " has a non-finite coordinate");
  }
  for (std::size_t ti = 0; ti < mesh.triangles.size(); ++ti) {
    const Tri& t = mesh.triangles[ti];
    for (std::uint32_t v : t) {
      if (v >= mesh.positions.size())
        throw InvalidInputError("preprocess_mesh: triangle " + std::to_string(ti) +
                                " uses vertex " + std::to_string(v) + " but there are only " +
                                std::to_string(mesh.positions.size()));
    }
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
      throw InvalidInputError("preprocess_mesh: triangle " + std::to_string(ti) +
                              " repeats a vertex");
  }
}

// Runs the edit passes. Each face carries a bound on how far it lies from the
// input surface; an edit's bound is its own movement plus the largest bound
// of the faces it replaces (triangle inequality on Hausdorff distances).
class Editor {
 public:
  Editor(OmMesh& om, double tolerance, double short_edge, double gain_deg)
      : m_(om), tolerance_(tolerance), short_edge_(short_edge), gain_deg_(gain_deg) {
    m_.add_property(bound_);
    for (FH f : m_.faces()) m_.property(bound_, f) = 0.0;
  }
  ~Editor() { m_.remove_property(bound_); }
  Editor(const Editor&) = delete;
  Editor& operator=(const Editor&) = delete;

  std::size_t flips = 0, collapses = 0;

  bool run_pass() {
    const std::size_t before = flips + collapses;
    if (short_edge_ > 0.0) {
      for (std::size_t i = 0, n = m_.n_edges(); i < n; ++i) {
        if (try_collapse(m_.edge_handle(static_cast<int>(i)))) ++collapses;
      }
    }
    for (std::size_t i = 0, n = m_.n_edges(); i < n; ++i) {
      if (try_flip(m_.edge_handle(static_cast<int>(i)))) ++flips;
    }
    m_.garbage_collection();
    return flips + collapses > before;
  }

 private:
  Vec3 face_normal(FH f) const {
    HH h = m_.halfedge_handle(f);
    const Vec3 a = pos(m_, m_.from_vertex_handle(h)), b = pos(m_, m_.to_vertex_handle(h));
    const Vec3 c = pos(m_, m_.to_vertex_handle(m_.next_halfedge_handle(h)));
    return (b - a).cross(c - a);
  }

  bool try_flip(EH e) {
    if (m_.status(e).deleted() || m_.is_boundary(e) || !m_.is_flip_ok(e)) return false;
    const HH h0 = m_.halfedge_handle(e, 0), h1 = m_.halfedge_handle(e, 1);
    const VH va = m_.from_vertex_handle(h0), vb = m_.to_vertex_handle(h0);
    const VH vc = m_.to_vertex_handle(m_.next_halfedge_handle(h0));
    const VH vd = m_.to_vertex_handle(m_.next_halfedge_handle(h1));
    if (m_.find_halfedge(vc, vd).is_valid()) return false;
    const Vec3 a = pos(m_, va), b = pos(m_, vb), c = pos(m_, vc), d = pos(m_, vd);
    const FH f0 = m_.face_handle(h0), f1 = m_.face_handle(h1);
    const Vec3 n0 = face_normal(f0), n1 = face_normal(f1);
    if (n0.squaredNorm() == 0.0 || n1.squaredNorm() == 0.0) return false;
    if (to_deg(angle_between(n0, n1)) > kFeatureAngleDeg) return false;

    const double old_min =
        std::min(triangle_min_angle_deg(a, b, c), triangle_min_angle_deg(b, a, d));
    const double new_min =
        std::min(triangle_min_angle_deg(a, d, c), triangle_min_angle_deg(d, b, c));
    if (new_min < old_min + gain_deg_) return false;

    // Over a plane where the quad projects strictly convex, both diagonal
    // choices are graphs of piecewise-linear heights agreeing at the corners,
    // so their largest gap sits where the diagonals cross.
    const Frame frame = frame_for(n0.normalized() + n1.normalized());
    const Vec2 pa = frame(a), pb = frame(b), pc = frame(c), pd = frame(d);
    const double eps = 1e-12 * std::max({(a - b).squaredNorm(), (c - d).squaredNorm(),
                                         (a - c).squaredNorm(), (b - d).squaredNorm()});
    if (area2(pa, pb, pc) <= eps || area2(pb, pa, pd) <= eps || area2(pa, pd, pc) <= eps ||
        area2(pd, pb, pc) <= eps)
      return false;
    const auto crossing = proper_crossing(pa, pb, pc, pd);
    if (!crossing) return false;
    const Vec3 on_old = a + crossing->first * (b - a), on_new = c + crossing->second * (d - c);
    const double bound =
        (on_old - on_new).norm() + std::max(m_.property(bound_, f0), m_.property(bound_, f1));
    if (bound > tolerance_) return false;

    m_.flip(e);
    m_.property(bound_, f0) = bound;
    m_.property(bound_, f1) = bound;
    return true;
  }

  bool try_collapse(EH e) {
    if (m_.status(e).deleted()) return false;
    const HH h0 = m_.halfedge_handle(e, 0);
    if ((pos(m_, m_.from_vertex_handle(h0)) - pos(m_, m_.to_vertex_handle(h0))).norm() >=
        short_edge_)
      return false;
    const HH h1 = m_.halfedge_handle(e, 1);
    const auto b0 = collapse_bound(h0), b1 = collapse_bound(h1);
    if (!b0 && !b1) return false;
    const bool use_first = b0 && (!b1 || *b0 <= *b1);
    const HH h = use_first ? h0 : h1;
    const double bound = use_first ? *b0 : *b1;
    const VH v0 = m_.from_vertex_handle(h), v1 = m_.to_vertex_handle(h);
    std::vector<FH> kept;
    for (HH out : m_.voh_range(v0)) {
      if (m_.to_vertex_handle(out) != v1 && m_.to_vertex_handle(m_.next_halfedge_handle(out)) != v1)
        kept.push_back(m_.face_handle(out));
    }
    m_.collapse(h);
    for (FH f : kept) m_.property(bound_, f) = bound;
    return true;
  }

  // Bound on the surface movement if v0 = from(h) is merged into v1 = to(h),
  // or nothing if the collapse is not allowed.
  std::optional<double> collapse_bound(HH h) {
    const VH v0 = m_.from_vertex_handle(h), v1 = m_.to_vertex_handle(h);
    // Boundary vertices stay where they are, so the outline never moves.
    if (m_.is_boundary(v0) || !m_.is_collapse_ok(h)) return std::nullopt;
    struct Corner {
      VH p, q;
      FH f;
    };
    std::vector<Corner> old_fan;
    for (HH out : m_.voh_range(v0)) {
      old_fan.push_back({m_.to_vertex_handle(out),
                         m_.to_vertex_handle(m_.next_halfedge_handle(out)), m_.face_handle(out)});
    }
    const Vec3 x0 = pos(m_, v0), x1 = pos(m_, v1);
    Vec3 normal = Vec3::Zero();
    double scale = 0.0;
    for (const Corner& k : old_fan) {
      normal += (pos(m_, k.p) - x0).cross(pos(m_, k.q) - x0);
      scale = std::max(scale, (pos(m_, k.p) - x0).squaredNorm());
    }
    if (normal.squaredNorm() == 0.0) return std::nullopt;
    const Frame frame = frame_for(normal);
    const double eps = 1e-12 * scale;
    const Vec2 p0 = frame(x0), p1 = frame(x1);

    double old_min = 180.0, new_min = 180.0, angle_sum = 0.0, inherited = 0.0;
    std::vector<Corner> new_fan;
    for (const Corner& k : old_fan) {
      const Vec3 xp = pos(m_, k.p), xq = pos(m_, k.q);
      const Vec2 pp = frame(xp), pq = frame(xq);
      if (area2(p0, pp, pq) <= eps) return std::nullopt;
      angle_sum += std::atan2(cross2(pp - p0, pq - p0), (pp - p0).dot(pq - p0));
      old_min = std::min(old_min, triangle_min_angle_deg(x0, xp, xq));
      inherited = std::max(inherited, m_.property(bound_, k.f));
      if (k.p == v1 || k.q == v1) continue;
      if (area2(p1, pp, pq) <= eps) return std::nullopt;
      if ((xp - x0).cross(xq - x0).dot((xp - x1).cross(xq - x1)) <= 0.0)
        return std::nullopt;  // normal flips
      // Two triangles on the same three vertices (a tetrahedron-like pocket)
      // pass OpenMesh's vertex link test but would glue together.
      for (HH side : {m_.find_halfedge(k.p, k.q), m_.find_halfedge(k.q, k.p)}) {
        if (side.is_valid() && !m_.is_boundary(side) &&
            m_.to_vertex_handle(m_.next_halfedge_handle(side)) == v1)
          return std::nullopt;
      }
      new_min = std::min(new_min, triangle_min_angle_deg(x1, xp, xq));
      new_fan.push_back(k);
    }
    // All projected angles positive and summing to one turn: the old fan is a
    // simple star polygon, and the positive new fan tiles the same polygon.
    if (std::abs(angle_sum - 2.0 * kPi) > 1e-6 || new_fan.empty()) return std::nullopt;
    if (new_min < std::min(old_min, kCollapseKeepAngleDeg)) return std::nullopt;

    // The height difference of the two patches is linear on the cells of
    // their overlay, so it peaks at v0's projection or at a crossing of an
    // old spoke (v0, p) with a new spoke (v1, p').
    std::optional<double> deviation;
    for (const Corner& k : new_fan) {
      const Vec3 xp = pos(m_, k.p), xq = pos(m_, k.q);
      const Vec2 pp = frame(xp), pq = frame(xq);
      const double total = area2(p1, pp, pq);
      const double w1 = area2(p0, pp, pq) / total, wp = area2(p1, p0, pq) / total,
                   wq = area2(p1, pp, p0) / total;
      if (std::min({w1, wp, wq}) >= -1e-9) {
        deviation = (x0 - (w1 * x1 + wp * xp + wq * xq)).norm();
        break;
      }
    }
    if (!deviation) return std::nullopt;
    for (const Corner& old_spoke : old_fan) {
      if (old_spoke.p == v1) continue;
      const Vec3 xo = pos(m_, old_spoke.p);
      for (const Corner& new_spoke : new_fan) {
        const Vec3 xn = pos(m_, new_spoke.p);
        const auto crossing = proper_crossing(p0, frame(xo), p1, frame(xn));
        if (!crossing) continue;
        const Vec3 on_old = x0 + crossing->first * (xo - x0),
                   on_new = x1 + crossing->second * (xn - x1);
        deviation = std::max(*deviation, (on_old - on_new).norm());
      }
    }
    const double bound = *deviation + inherited;
    if (bound > tolerance_) return std::nullopt;
    return bound;
  }

  OmMesh& m_;
  double tolerance_;
  double short_edge_;
  double gain_deg_;
  OpenMesh::FPropHandleT<double> bound_;
};

}  // namespace

PreprocessReport preprocess_mesh(TriangleMesh& mesh, const PreprocessOptions& options) {
  validate(mesh, options);
  PreprocessReport report;
  report.triangles_before = report.triangles_after = mesh.triangles.size();
  report.min_angle_before_deg = report.min_angle_after_deg = mesh_min_angle_deg(mesh);
  if (mesh.triangles.empty()) return report;

  OmMesh om;
  build_openmesh(mesh, om);
  double edge_sum = 0.0;
  for (EH e : om.edges()) edge_sum += om.calc_edge_length(e);
  const double mean_edge = edge_sum / static_cast<double>(std::max<std::size_t>(om.n_edges(), 1));
  const double diagonal = bounding_box(mesh).diagonal();
  // The slack absorbs rounding in the bounds, so flat regions can always be edited.
  const double tolerance = options.surface_tolerance * diagonal + 1e-12 * diagonal;

  Editor editor(om, tolerance, options.short_edge_fraction * mean_edge, options.min_angle_gain_deg);
  for (int pass = 0; pass < options.max_passes; ++pass) {
    if (!editor.run_pass()) break;
  }
  report.edges_flipped = editor.flips;
  report.edges_collapsed = editor.collapses;
  if (editor.flips + editor.collapses == 0) return report;

  TriangleMesh edited = extract(om);
  report.max_surface_deviation =
      std::max(sampled_deviation(edited, mesh), sampled_deviation(mesh, edited));
  report.triangles_after = edited.triangles.size();
  report.min_angle_after_deg = mesh_min_angle_deg(edited);
  mesh = std::move(edited);
  return report;
}

}  // namespace shotpaint
