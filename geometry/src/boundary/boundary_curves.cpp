#include "shotpaint/geometry/boundary/boundary_curves.h"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <string>

#include "shotpaint/geometry/boundary/surface_projection.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/primitive_distance.h"

namespace shotpaint {
namespace {

constexpr std::uint32_t kNoVertex = 0xFFFFFFFFu;

double polyline_length(const std::vector<Vec3>& p, bool closed) {
  double length = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) length += (p[i] - p[i - 1]).norm();
  if (closed && p.size() > 2) length += (p.front() - p.back()).norm();
  return length;
}

// The traced polyline as degenerate triangles (a, b, b), so the triangle BVH's
// closest-point query measures distance to the polyline.
TriangleMesh segments_as_triangles(const std::vector<Vec3>& p, bool closed) {
  TriangleMesh m;
  m.positions = p;
  const std::size_t n = p.size();
  const std::size_t segments = closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const auto a = static_cast<std::uint32_t>(i), b = static_cast<std::uint32_t>((i + 1) % n);
    m.triangles.push_back({a, b, b});
  }
  if (m.triangles.empty()) m.triangles.push_back({0, 0, 0});
  return m;
}

void check(double value, const char* what) {
  if (!std::isfinite(value) || value < 0.0) {
    throw InvalidInputError(std::string(what) + " must be a non-negative number, got " +
                            std::to_string(value));
  }
}

// The leaves around every vertex that lies on a curve, found in one pass
// over the triangles (a mark per corner), stored compactly.
class CurveNeighbourhood {
 public:
  CurveNeighbourhood(const LeafMesh& leaves, const std::vector<BoundaryCurve>& curves)
      : mesh_(leaves.mesh), slot_(leaves.mesh.positions.size(), kNoVertex) {
    std::uint32_t slots = 0;
    for (const BoundaryCurve& c : curves) {
      for (std::uint32_t v : c.vertices) {
        if (slot_[v] == kNoVertex) slot_[v] = slots++;
      }
    }
    first_.assign(slots + 1, 0);
    for (const Tri& t : mesh_.triangles) {
      for (std::uint32_t v : t) {
        if (slot_[v] != kNoVertex) ++first_[slot_[v] + 1];
      }
    }
    for (std::uint32_t s = 0; s < slots; ++s) first_[s + 1] += first_[s];
    leaves_.resize(first_.back());
    std::vector<std::uint32_t> fill(first_.begin(), first_.end() - 1);
    for (std::uint32_t t = 0; t < mesh_.triangles.size(); ++t) {
      for (std::uint32_t v : mesh_.triangles[t]) {
        if (slot_[v] != kNoVertex) leaves_[fill[slot_[v]]++] = t;
      }
    }
  }

  bool on_curve(std::uint32_t v) const { return slot_[v] != kNoVertex; }
  std::span<const std::uint32_t> leaves_at(std::uint32_t v) const {
    const std::uint32_t s = slot_[v];
    return {leaves_.data() + first_[s], leaves_.data() + first_[s + 1]};
  }
  // Third corner of the leaf that runs a->b (a on a curve), or kNoVertex.
  std::uint32_t apex(std::uint32_t a, std::uint32_t b) const {
    for (std::uint32_t t : leaves_at(a)) {
      const Tri& tri = mesh_.triangles[t];
      for (int j = 0; j < 3; ++j) {
        if (tri[j] == a && tri[(j + 1) % 3] == b) return tri[(j + 2) % 3];
      }
    }
    return kNoVertex;
  }

 private:
  const TriangleMesh& mesh_;
  std::vector<std::uint32_t> slot_;   // per vertex: index among curve vertices
  std::vector<std::uint32_t> first_;  // per slot: start in leaves_
  std::vector<std::uint32_t> leaves_;
};

// Painting only refines leaves to below d' near the tool; once the stroke is
// over, uniform families merge back, so the unpainted leaves along a
// boundary are often 1.5-2 d' long (and on a base-mesh line, whole base
// triangles). When it painted, the leaf across a traced edge was about as
// small as the traced edges, so the tool's edge is taken to lie most likely
// within this many local traced-edge lengths of the staircase. Measured over
// the tests' plane, sphere and cylinders: 1.25 gives the smallest worst case
// (1 or less puts the likely part short of the truth, 1.5 or more lets
// merged leaves pull the curve out).
constexpr double kReachCap = 1.25;

// A leaf edge from a curve vertex (inside the tool) to a vertex of the
// unpainted side that is on no curve (outside it): the tool's edge crossed
// it somewhere.
struct Crossing {
  Vec3 mid;             // of the likely part
  Vec3 along;           // inner end -> outer end
  Vec3 likely;          // inner end -> end of the likely part (kReachCap)
  Vec3 surface_normal;  // of the leaf it came from, unit
  double key = 0.0;     // roughly where along the curve, in key intervals
};

// The polyline the smoothing starts from. Where the painted side is known,
// each traced edge contributes the point halfway across the unpainted leaf
// beyond it (towards its apex, at most kReachCap edge lengths away): the
// edge's corners were inside the tool and the apex was not, whereas the
// staircase itself sits 0.3 d' inside the tool's circle on average on the
// tests' plane and sphere, more than the 0.25 d' the curve may be off. Open
// curves keep their end vertices. `vertex_at` receives each traced vertex's
// index in the guide, to place crossings along it.
std::vector<Vec3> guide_polyline(const BoundaryCurve& c, const LeafMesh& leaves,
                                 const CurveNeighbourhood& around, PaintedSide side,
                                 std::vector<std::size_t>& vertex_at) {
  const std::size_t n = c.vertices.size();
  vertex_at.resize(n);
  for (std::size_t i = 0; i < n; ++i) vertex_at[i] = i;
  if (side == PaintedSide::kUnknown || n < 2) return c.points;
  const std::size_t edges = c.closed ? n : n - 1;
  std::vector<Vec3> out;
  out.reserve(edges + 2);
  if (!c.closed) out.push_back(c.points.front());
  for (std::size_t i = 0; i < edges; ++i) {
    const std::uint32_t a = c.vertices[i], b = c.vertices[(i + 1) % n];
    const Vec3 mid = 0.5 * (c.points[i] + c.points[(i + 1) % n]);
    // The left leaf runs a->b (its interior is on the left of its edges).
    const std::uint32_t apex = side == PaintedSide::kLeft ? around.apex(b, a) : around.apex(a, b);
    if (apex == kNoVertex) {
      out.push_back(mid);
      continue;
    }
    Vec3 reach = leaves.mesh.positions[apex] - mid;
    const double cap = kReachCap * (c.points[(i + 1) % n] - c.points[i]).norm();
    if (reach.norm() > cap) reach *= cap / reach.norm();
    out.push_back(mid + 0.5 * reach);
  }
  if (!c.closed) {
    out.push_back(c.points.back());
    for (std::size_t i = 0; i < n; ++i) vertex_at[i] = i + (i == n - 1 ? 1 : 0);
  }
  return out;
}

Vec3 unit_normal(const TriangleMesh& m, const Tri& t) {
  const Vec3 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
  const Vec3 n = (b - a).cross(c - a);
  const double len = n.norm();
  return len > 0.0 ? Vec3(n / len) : Vec3::Zero();
}

std::vector<Crossing> crossings_of(const BoundaryCurve& c, const LeafMesh& leaves,
                                   const CurveNeighbourhood& around, PaintedSide side,
                                   const std::vector<double>& vertex_key) {
  std::vector<Crossing> out;
  if (side == PaintedSide::kUnknown) return out;
  const Material outside = side == PaintedSide::kLeft ? c.right : c.left;
  const std::size_t n = c.vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t u = c.vertices[i];
    // Mean length of the traced edges at u.
    double local_edge = 0.0;
    int edges = 0;
    if (c.closed || i + 1 < n) local_edge += (c.points[(i + 1) % n] - c.points[i]).norm(), ++edges;
    if (c.closed || i > 0) local_edge += (c.points[(i + n - 1) % n] - c.points[i]).norm(), ++edges;
    local_edge /= std::max(edges, 1);
    for (std::uint32_t t : around.leaves_at(u)) {
      if (leaves.materials[t] != outside) continue;
      const Tri& tri = leaves.mesh.triangles[t];
      // Each edge u->w is taken from the one leaf that runs it that way; its
      // twin runs w->u. Both have the same material, or w would be on a curve.
      for (int j = 0; j < 3; ++j) {
        if (tri[j] != u) continue;
        const std::uint32_t w = tri[(j + 1) % 3];
        if (around.on_curve(w)) continue;
        const Vec3& p = leaves.mesh.positions[u];
        const Vec3 along = leaves.mesh.positions[w] - p;
        Vec3 likely = along;
        const double cap = kReachCap * local_edge;
        if (likely.norm() > cap) likely *= cap / likely.norm();
        out.push_back(
            {p + 0.5 * likely, along, likely, unit_normal(leaves.mesh, tri), vertex_key[i]});
      }
    }
  }
  return out;
}

// Arc-length integral of a polyline's position, so that the mean position
// over any stretch is a difference of two values. A closed polyline repeats
// with period `length`.
class PolylineIntegral {
 public:
  PolylineIntegral(const std::vector<Vec3>& line, bool closed) : line_(line), closed_(closed) {
    const std::size_t edges = closed ? line.size() : line.size() - 1;
    length_at_.assign(edges + 1, 0.0);
    integral_at_.assign(edges + 1, Vec3::Zero());
    for (std::size_t i = 0; i < edges; ++i) {
      const Vec3& a = line[i];
      const Vec3& b = line[(i + 1) % line.size()];
      const double l = (b - a).norm();
      length_at_[i + 1] = length_at_[i] + l;
      integral_at_[i + 1] = integral_at_[i] + 0.5 * l * (a + b);
    }
  }
  double length() const { return length_at_.back(); }
  double length_at(std::size_t vertex) const { return length_at_[vertex]; }

  Vec3 integral(double s) const {
    const double total = length();
    Vec3 wraps = Vec3::Zero();
    if (closed_) {
      const double turns = std::floor(s / total);
      s -= turns * total;
      wraps = turns * integral_at_.back();
    }
    s = std::clamp(s, 0.0, total);
    const auto upper = std::upper_bound(length_at_.begin(), length_at_.end(), s);
    const std::size_t i = std::min<std::size_t>(
        std::max<std::ptrdiff_t>(upper - length_at_.begin() - 1, 0), length_at_.size() - 2);
    const Vec3& a = line_[i];
    const Vec3& b = line_[(i + 1) % line_.size()];
    const double t = s - length_at_[i];
    const double l = length_at_[i + 1] - length_at_[i];
    const Vec3 partial = l > 0.0 ? Vec3(t * a + (0.5 * t * t / l) * (b - a)) : Vec3::Zero();
    return wraps + integral_at_[i] + partial;
  }

  // Mean position over [s - half, s + half].
  Vec3 mean(double s, double half) const {
    return (integral(s + half) - integral(s - half)) / (2.0 * half);
  }

 private:
  const std::vector<Vec3>& line_;
  bool closed_;
  std::vector<double> length_at_;
  std::vector<Vec3> integral_at_;
};

// Key points `step` apart by arc length, each the mean of the polyline over
// its own step-wide stretch rather than the polyline's point there. The
// spline interpolates its keys, so keys picked off a staircase keep its
// steps (0.7 d' off the circle on the plane test, against 0.3 d' for the
// mean); the mean removes them and shrinks a curve of radius r by only
// step^2 / (24 r). Open curves keep their ends exactly, and the stretch
// narrows towards them so it never reaches past an end.
std::vector<Vec3> averaged_key_points(const PolylineIntegral& integral, const Vec3& front,
                                      const Vec3& back, bool closed, std::size_t intervals) {
  const double total = integral.length();
  const double step = total / static_cast<double>(intervals);
  std::vector<Vec3> keys;
  keys.reserve(intervals + 1);
  if (closed) {
    for (std::size_t k = 0; k < intervals; ++k) keys.push_back(integral.mean(k * step, 0.5 * step));
    return keys;
  }
  keys.push_back(front);
  for (std::size_t k = 1; k < intervals; ++k) {
    const double s = k * step;
    keys.push_back(integral.mean(s, std::min({0.5 * step, s, total - s})));
  }
  keys.push_back(back);
  return keys;
}

// Fitting the keys to the crossings. Each crossing brackets the curve: it
// must pass between the crossing's inner end (inside the tool) and its outer
// end (outside). A leaf edge running nearly along the curve brackets it
// tightly, one running across it, or a large leaf left by merging, hardly at
// all; on the test sphere long stretches have only brackets 1.4-1.9 d' wide.
// The midpoints of wide brackets are poor guesses, so the fit lets the
// brackets act as constraints (a stiff penalty outside them), keeps the
// curve smooth (third differences of the keys, which a circle barely has),
// and only weakly pulls it towards the midpoints, weighted by the inverse
// square of each bracket's width. Where brackets are wide, the curve then
// follows the tight ones on either side rather than the wide midpoints.
// All weights are relative to the mean crossing length `unit`. Of midpoint
// to smoothness ratios 0.005-0.2 tried on the tests' shapes, 0.1 gave the
// smallest worst cases (0.15 d' plane, 0.22 d' sphere); only the ratio
// matters while the outside weight is far larger than both.
struct FitWeights {
  double outside_bracket = 1e3;
  double midpoint = 0.1;
  double smoothness = 1.0;
};
constexpr std::size_t kFitPasses = 3;         // spline re-evaluated between passes
constexpr std::size_t kConstraintRounds = 8;  // which brackets bind, per pass
constexpr double kWidthFloorFraction = 0.05;  // of the edge length: no bracket is exact

struct Bracket {
  std::size_t interval;  // key interval it falls in
  double fraction;       // where in it, 0..1
  double lo, hi, mid;    // sideways offsets from the current curve, towards the unpainted side
  double weight;         // of the midpoint pull
};

// One pass; returns false when the spline dropped coincident keys, so that
// dense samples no longer line up with keys.
bool fit_keys(std::vector<Vec3>& keys, const std::vector<Crossing>& crossings, bool closed,
              const SmoothingOptions& smoothing, PaintedSide side, double unit) {
  const std::size_t per = smoothing.samples_per_segment;
  const std::size_t m = keys.size();
  const std::size_t key_segments = closed ? m : m - 1;
  const std::vector<Vec3> dense = catmull_rom(keys, closed, smoothing);
  if (m < (closed ? 4u : 3u) || dense.size() != key_segments * per + (closed ? 0 : 1)) {
    return false;
  }
  const std::size_t segments = key_segments * per;
  const std::size_t nd = dense.size();
  std::vector<double> s_at(segments + 1, 0.0);
  for (std::size_t j = 0; j < segments; ++j) {
    s_at[j + 1] = s_at[j] + (dense[(j + 1) % nd] - dense[j]).norm();
  }
  if (s_at.back() <= 0.0) return false;

  // Brackets, and each key's sideways direction (hat-weighted over its brackets).
  std::vector<Bracket> brackets;
  brackets.reserve(crossings.size());
  std::vector<Vec3> normal(m, Vec3::Zero());
  const auto count = std::ptrdiff_t(segments);
  for (const Crossing& c : crossings) {
    const auto k0 = static_cast<std::ptrdiff_t>(std::floor(c.key));
    std::ptrdiff_t first = (k0 - 2) * std::ptrdiff_t(per), last = (k0 + 3) * std::ptrdiff_t(per);
    if (!closed) first = std::max<std::ptrdiff_t>(first, 0), last = std::min(last, count);
    double best = std::numeric_limits<double>::infinity(), best_t = 0.0;
    std::size_t best_j = 0;
    for (std::ptrdiff_t jj = first; jj < last; ++jj) {
      const auto j = std::size_t(((jj % count) + count) % count);
      double t = 0.0;
      const double d = point_segment_distance_squared(c.mid, dense[j], dense[(j + 1) % nd], &t);
      if (d < best) best = d, best_t = t, best_j = j;
    }
    if (!std::isfinite(best)) continue;
    const Vec3 a = dense[best_j], b = dense[(best_j + 1) % nd];
    if ((b - a).norm() <= 0.0) continue;
    const Vec3 tangent = (b - a).normalized();
    // Seen from outside, the right-hand side of the walking direction is
    // tangent x normal: the unpainted side when the left was painted.
    Vec3 sideways = side == PaintedSide::kLeft ? tangent.cross(c.surface_normal)
                                               : c.surface_normal.cross(tangent);
    if (sideways.norm() < 0.5) continue;  // the leaf stands on edge to the curve
    sideways.normalize();
    const Vec3 closest = a + best_t * (b - a);
    const double width = std::abs(c.likely.dot(sideways));
    const double floor = kWidthFloorFraction * c.likely.norm();
    Bracket br;
    br.interval = best_j / per;
    const double s0 = s_at[br.interval * per], s1 = s_at[(br.interval + 1) * per];
    br.fraction =
        s1 > s0 ? std::clamp((s_at[best_j] + best_t * (b - a).norm() - s0) / (s1 - s0), 0.0, 1.0)
                : 0.0;
    br.lo = (c.mid - 0.5 * c.likely - closest).dot(sideways);
    br.hi = (c.mid - 0.5 * c.likely + c.along - closest).dot(sideways);
    br.mid = (c.mid - closest).dot(sideways);
    br.weight = 1.0 / (width * width + floor * floor);
    brackets.push_back(br);
    normal[br.interval] += (1.0 - br.fraction) * sideways;
    normal[(br.interval + 1) % m] += br.fraction * sideways;
  }
  // Unknowns: offsets y[k] of the keys along normal[k]. Open curves keep
  // their ends; a key with no bracket nearby moves only with its neighbours.
  std::vector<bool> free(m, true);
  if (!closed) free[0] = free[m - 1] = false;
  for (std::size_t k = 0; k < m; ++k) {
    if (normal[k].norm() > 0.0)
      normal[k].normalize();
    else
      free[k] = false;
  }
  const FitWeights weights;
  const double scale = 1.0 / (unit * unit);
  using Triplet = Eigen::Triplet<double>;
  std::vector<Triplet> smooth_a;
  Eigen::VectorXd smooth_b = Eigen::VectorXd::Zero(Eigen::Index(m));
  const double c3[4] = {-1.0, 3.0, -3.0, 1.0};
  for (std::size_t k = 0; k + (closed ? 0 : 3) < m; ++k) {
    std::size_t idx[4];
    Vec3 residual = Vec3::Zero();
    for (int j = 0; j < 4; ++j) idx[j] = (k + std::size_t(j)) % m, residual += c3[j] * keys[idx[j]];
    const double w = weights.smoothness * scale;
    for (int i = 0; i < 4; ++i) {
      if (!free[idx[i]]) continue;
      smooth_b[Eigen::Index(idx[i])] -= w * c3[i] * normal[idx[i]].dot(residual);
      for (int j = 0; j < 4; ++j) {
        if (!free[idx[j]]) continue;
        smooth_a.emplace_back(Eigen::Index(idx[i]), Eigen::Index(idx[j]),
                              w * c3[i] * c3[j] * normal[idx[i]].dot(normal[idx[j]]));
      }
    }
  }
  for (std::size_t k = 0; k < m; ++k) {
    // Fixed keys get an identity row; free ones a whisker of stiffness so the
    // system stays definite where no bracket reaches.
    smooth_a.emplace_back(Eigen::Index(k), Eigen::Index(k), free[k] ? 1e-6 * scale : 1.0);
  }
  // Which brackets bind depends on the solution: solve, see which are
  // violated, solve again, until the set (and so the solution) stops changing.
  Eigen::VectorXd y = Eigen::VectorXd::Zero(Eigen::Index(m));
  std::vector<Triplet> entries;
  Eigen::SparseMatrix<double> a{Eigen::Index(m), Eigen::Index(m)};
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  for (std::size_t round = 0; round < kConstraintRounds; ++round) {
    entries = smooth_a;
    Eigen::VectorXd rhs = smooth_b;
    for (const Bracket& br : brackets) {
      const std::size_t k1 = (br.interval + 1) % m;
      const auto i0 = Eigen::Index(br.interval), i1 = Eigen::Index(k1);
      const double h0 = free[br.interval] ? 1.0 - br.fraction : 0.0;
      const double h1 = free[k1] ? br.fraction : 0.0;
      const double f = h0 * y[i0] + h1 * y[i1];
      double w = weights.midpoint * br.weight;
      double target_sum = w * br.mid;
      if (f < br.lo || f > br.hi) {
        const double stiff = weights.outside_bracket * scale;
        w += stiff;
        target_sum += stiff * (f < br.lo ? br.lo : br.hi);
      }
      entries.emplace_back(i0, i0, w * h0 * h0);
      entries.emplace_back(i1, i1, w * h1 * h1);
      entries.emplace_back(i0, i1, w * h0 * h1);
      entries.emplace_back(i1, i0, w * h0 * h1);
      rhs[i0] += h0 * target_sum;
      rhs[i1] += h1 * target_sum;
    }
    a.setFromTriplets(entries.begin(), entries.end());
    if (round == 0) solver.analyzePattern(a);
    solver.factorize(a);
    if (solver.info() != Eigen::Success) return false;
    const Eigen::VectorXd next = solver.solve(rhs);
    if (!next.allFinite()) return false;
    const bool settled = (next - y).lpNorm<Eigen::Infinity>() < 1e-6 * unit;
    y = next;
    if (settled) break;
  }
  for (std::size_t k = 0; k < m; ++k) {
    if (free[k]) keys[k] += y[Eigen::Index(k)] * normal[k];
  }
  return true;
}

// Which curves cross themselves or another curve: two segments that are not
// neighbours on one curve, or that belong to different curves and share no
// end (curves meet at junctions), come closer than `eps`. The curves lie on
// the surface, so a crossing shows up as a distance of zero to rounding.
std::vector<bool> crossing_curves(const std::vector<std::vector<Vec3>>& curves,
                                  const std::vector<bool>& closed, double eps) {
  // Points closer than eps to the previous one (the projection can add one
  // where a sample lies on an edge) would make their neighbours look like
  // touching segments.
  TriangleMesh segments;
  struct Segment {
    std::uint32_t curve, index, count;
  };
  std::vector<Segment> owner;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    std::vector<Vec3> p;
    for (const Vec3& x : curves[c]) {
      if (p.empty() || (x - p.back()).norm() >= eps) p.push_back(x);
    }
    while (closed[c] && p.size() > 1 && (p.front() - p.back()).norm() < eps) p.pop_back();
    if (p.size() < 2) continue;
    const auto first = static_cast<std::uint32_t>(segments.positions.size());
    const auto n = static_cast<std::uint32_t>(p.size());
    const std::uint32_t count = closed[c] && n > 2 ? n : n - 1;
    segments.positions.insert(segments.positions.end(), p.begin(), p.end());
    for (std::uint32_t i = 0; i < count; ++i) {
      const std::uint32_t next = first + (i + 1) % n;
      segments.triangles.push_back({first + i, next, next});
      owner.push_back({static_cast<std::uint32_t>(c), i, count});
    }
  }
  std::vector<bool> crossing(curves.size(), false);
  if (segments.triangles.empty()) return crossing;
  const TriangleBvh bvh(segments);
  std::vector<std::uint32_t> near;
  for (std::uint32_t i = 0; i < segments.triangles.size(); ++i) {
    const Vec3& a = segments.positions[segments.triangles[i][0]];
    const Vec3& b = segments.positions[segments.triangles[i][1]];
    Box3 box;
    box.extend(a.cwiseMin(b) - Vec3::Constant(eps));
    box.extend(a.cwiseMax(b) + Vec3::Constant(eps));
    near.clear();
    bvh.overlapping(box, near);
    for (const std::uint32_t j : near) {
      if (j <= i) continue;  // each pair once
      const Segment &si = owner[i], &sj = owner[j];
      const Vec3& x = segments.positions[segments.triangles[j][0]];
      const Vec3& y = segments.positions[segments.triangles[j][1]];
      Vec3 a2 = a, b2 = b, x2 = x, y2 = y;
      if (si.curve == sj.curve) {
        const std::uint32_t gap = sj.index - si.index;
        if (gap <= 1 || gap == si.count - 1) continue;  // neighbours, the closing one too
      } else {
        // Two curves meeting at a junction share that end: test the segments
        // without their last hundredth there, so only a real crossing counts.
        auto pull = [&](Vec3& end, const Vec3& other, const Vec3& p, const Vec3& q) {
          if ((end - p).norm() < eps || (end - q).norm() < eps) end += 0.01 * (other - end);
        };
        pull(a2, b, x, y);
        pull(b2, a, x, y);
        pull(x2, y, a, b);
        pull(y2, x, a, b);
      }
      if (segment_segment_distance_squared(a2, b2, x2, y2) < eps * eps) {
        crossing[si.curve] = crossing[sj.curve] = true;
      }
    }
  }
  return crossing;
}

// Traced staircase -> smooth curve (not yet on the surface).
std::vector<Vec3> fit_stretch(const BoundaryCurve& traced, const LeafMesh& leaves,
                              const CurveNeighbourhood& around, const BoundaryOptions& options) {
  const std::size_t n = traced.points.size();
  const std::size_t edges = traced.closed ? n : n - 1;
  const double raw_length = polyline_length(traced.points, traced.closed);
  SmoothingOptions smoothing;
  smoothing.kind = options.kind;
  smoothing.samples_per_segment = options.samples_per_segment;
  smoothing.spacing = options.spacing > 0.0 ? options.spacing
                                            : options.auto_spacing_edges * raw_length /
                                                  double(std::max<std::size_t>(edges, 1));
  if (n < 2 || !(smoothing.spacing > 0.0)) return traced.points;  // nothing to smooth
  std::vector<std::size_t> vertex_at;
  const std::vector<Vec3> guide =
      guide_polyline(traced, leaves, around, options.painted_side, vertex_at);
  const PolylineIntegral integral(guide, traced.closed);
  const double total = integral.length();
  if (total <= 0.0) return {guide.front()};
  const auto rounded = static_cast<std::size_t>(std::llround(total / smoothing.spacing));
  // A loop, or an open curve that leaves a junction and comes back to it,
  // needs three keys to enclose anything.
  const bool loop = traced.closed || traced.points.front() == traced.points.back();
  const std::size_t intervals = std::max<std::size_t>(loop ? 3 : 1, rounded);
  std::vector<Vec3> keys =
      averaged_key_points(integral, guide.front(), guide.back(), traced.closed, intervals);
  std::vector<double> vertex_key(n);
  const double step = total / double(intervals);
  for (std::size_t i = 0; i < n; ++i) vertex_key[i] = integral.length_at(vertex_at[i]) / step;
  const std::vector<Crossing> crossings =
      crossings_of(traced, leaves, around, options.painted_side, vertex_key);
  double unit = 0.0;
  for (const Crossing& c : crossings) unit += c.along.norm();
  if (!crossings.empty()) unit /= double(crossings.size());
  for (std::size_t i = 0; i < kFitPasses && unit > 0.0; ++i) {
    if (!fit_keys(keys, crossings, traced.closed, smoothing, options.painted_side, unit)) break;
  }
  return catmull_rom(keys, traced.closed, smoothing);
}

// Which traced edges run along a fold sharper than the crease angle: the
// leaves on their two sides (a, b, p) and (b, a, q) have normals further
// apart than that. Runs of a single edge do not count (a staircase step
// across a coarse, bent tessellation).
constexpr std::size_t kLeastCreaseRun = 2;
// Shorter stretches between creases stay as traced.
constexpr std::size_t kLeastSmoothedStretch = 3;
std::vector<bool> crease_edges(const BoundaryCurve& traced, const LeafMesh& leaves,
                               const CurveNeighbourhood& around, double angle_deg) {
  const std::size_t n = traced.vertices.size();
  const std::size_t edges = traced.closed ? n : n - 1;
  std::vector<bool> crease(edges, false);
  if (n < 2 || angle_deg >= 180.0) return crease;
  const double cos_limit = std::cos(angle_deg * std::numbers::pi / 180.0);
  const auto& x = leaves.mesh.positions;
  for (std::size_t i = 0; i < edges; ++i) {
    const std::uint32_t a = traced.vertices[i], b = traced.vertices[(i + 1) % n];
    const std::uint32_t p = around.apex(a, b), q = around.apex(b, a);
    if (p == kNoVertex || q == kNoVertex) continue;
    const Vec3 left = (x[b] - x[a]).cross(x[p] - x[a]);
    const Vec3 right = (x[a] - x[b]).cross(x[q] - x[b]);
    if (left.norm() > 0.0 && right.norm() > 0.0) {
      crease[i] = left.normalized().dot(right.normalized()) < cos_limit;
    }
  }
  // Drop runs shorter than kLeastCreaseRun, walking a closed curve from
  // just after one of its plain edges so that no run wraps round the walk.
  const auto plain = std::find(crease.begin(), crease.end(), false);
  if (plain == crease.end()) return crease;
  const std::size_t start = traced.closed ? std::size_t(plain - crease.begin()) + 1 : 0;
  for (std::size_t k = 0; k < edges;) {
    if (!crease[(start + k) % edges]) {
      ++k;
      continue;
    }
    std::size_t end = k;
    while (end < edges && crease[(start + end) % edges]) ++end;
    if (end - k < kLeastCreaseRun) {
      for (std::size_t m = k; m < end; ++m) crease[(start + m) % edges] = false;
    }
    k = end;
  }
  return crease;
}

// The staircase where it runs along a crease, smoothed (fit_stretch)
// between the creases as open stretches whose ends, on the creases, stay.
std::vector<Vec3> fit_curve(const BoundaryCurve& traced, const LeafMesh& leaves,
                            const CurveNeighbourhood& around, const BoundaryOptions& options,
                            std::size_t* on_folds = nullptr) {
  const std::vector<bool> crease = crease_edges(traced, leaves, around, options.crease_angle_deg);
  const std::size_t edges = crease.size();
  const auto creases = std::size_t(std::count(crease.begin(), crease.end(), true));
  if (on_folds != nullptr) *on_folds = creases;
  if (creases == 0) return fit_stretch(traced, leaves, around, options);
  if (creases == edges) return traced.points;
  const std::size_t n = traced.vertices.size();
  // A closed curve is walked from the start of one of its crease runs.
  std::size_t first = 0;
  if (traced.closed) {
    while (!(crease[first] && !crease[(first + edges - 1) % edges])) ++first;
  }
  std::vector<Vec3> out;
  std::size_t i = 0;
  while (i < edges) {
    const std::size_t e0 = (first + i) % edges;
    std::size_t j = i + 1;
    while (j < edges && crease[(first + j) % edges] == crease[e0]) ++j;
    // Edges i..j-1 of the walk, vertices i..j.
    BoundaryCurve stretch;
    stretch.left = traced.left;
    stretch.right = traced.right;
    stretch.start = stretch.end = CurveEnd::kJunction;
    for (std::size_t k = i; k <= j; ++k) {
      stretch.vertices.push_back(traced.vertices[(first + k) % n]);
      stretch.points.push_back(traced.points[(first + k) % n]);
    }
    const bool smooth = !crease[e0] && j - i >= kLeastSmoothedStretch;
    const std::vector<Vec3> part =
        smooth ? fit_stretch(stretch, leaves, around, options) : stretch.points;
    out.insert(out.end(), part.begin(), part.end() - 1);  // its last point starts the next
    i = j;
  }
  if (!traced.closed) out.push_back(traced.points.back());
  return out;
}

}  // namespace

std::vector<SmoothBoundary> smooth_boundaries(const LeafMesh& leaves, const TriangleBvh& surface,
                                              const BoundaryOptions& options) {
  check(options.spacing, "the key-point spacing");
  check(options.surface_tolerance, "the surface tolerance");
  check(options.auto_spacing_edges, "the automatic spacing factor");
  if (!(options.crease_angle_deg > 0.0 && options.crease_angle_deg <= 180.0)) {
    throw InvalidInputError("the crease angle must be above 0 and at most 180 degrees, got " +
                            std::to_string(options.crease_angle_deg));
  }
  if (options.spacing == 0.0 && options.auto_spacing_edges == 0.0) {
    throw InvalidInputError(
        "the automatic spacing factor must be positive when no spacing is given");
  }
  // The walk puts the curves on the surface exactly where it can; the
  // tolerance only measures a segment it could not resolve within the
  // default 20 halvings.
  ProjectionOptions projection;
  projection.tolerance = options.surface_tolerance > 0.0
                             ? options.surface_tolerance
                             : 1e-6 * bounding_box(leaves.mesh).diagonal();
  std::vector<BoundaryCurve> traced_curves = trace_boundaries(leaves);
  const CurveNeighbourhood around(leaves, traced_curves);
  std::vector<SmoothBoundary> out;
  out.reserve(traced_curves.size());
  const double crossing_eps = 1e-9 * bounding_box(leaves.mesh).diagonal();
  BoundaryOptions on_staircase = options;
  on_staircase.painted_side = PaintedSide::kUnknown;
  const std::size_t count = traced_curves.size();
  std::vector<ProjectedCurve> projected(count);
  std::vector<bool> closed(count);
  std::vector<std::size_t> folds(count, 0);
  for (std::size_t c = 0; c < count; ++c) {
    const BoundaryCurve& traced = traced_curves[c];
    closed[c] = traced.closed;
    projected[c] = project_onto_surface(
        surface, fit_curve(traced, leaves, around, options, &folds[c]), traced.closed, projection);
  }
  // Moving a tight bend out to where the tool's edge ran, or smoothing across
  // a neck narrower than the key spacing, can fold a curve over itself or
  // over a neighbouring region's curve. Such curves follow the staircase
  // instead: smoothed along it where that is clean, else the traced edges
  // themselves, which never cross.
  std::vector<bool> fallen(count, false);
  for (int stage = 0; stage < 2; ++stage) {
    std::vector<std::vector<Vec3>> points(count);
    for (std::size_t c = 0; c < count; ++c) points[c] = projected[c].points;
    const std::vector<bool> crossing = crossing_curves(points, closed, crossing_eps);
    bool any = false;
    for (std::size_t c = 0; c < count; ++c) {
      if (!crossing[c]) continue;
      any = true;
      fallen[c] = true;
      const BoundaryCurve& traced = traced_curves[c];
      const bool smooth = stage == 0 && options.painted_side != PaintedSide::kUnknown;
      projected[c] = project_onto_surface(
          surface, smooth ? fit_curve(traced, leaves, around, on_staircase) : traced.points,
          traced.closed, projection);
    }
    if (!any) break;
  }
  for (std::size_t c = 0; c < count; ++c) {
    BoundaryCurve& traced = traced_curves[c];
    SmoothBoundary b;
    b.on_staircase = fallen[c];
    b.edges_on_folds = folds[c];
    b.points = std::move(projected[c].points);
    b.max_surface_distance = projected[c].max_surface_distance;
    b.length = polyline_length(b.points, traced.closed);
    const TriangleMesh raw = segments_as_triangles(traced.points, traced.closed);
    const TriangleBvh raw_bvh(raw);
    for (const Vec3& p : b.points) {
      b.max_raw_distance = std::max(b.max_raw_distance, raw_bvh.closest_point(p).distance);
    }
    b.traced = std::move(traced);
    out.push_back(std::move(b));
  }
  return out;
}

}  // namespace shotpaint
