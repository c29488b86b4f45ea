#include "curve_repaint_split.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "shotpaint/geometry/errors.h"

namespace shotpaint::repaint_detail {
namespace {

// One triangle to cut: its corners, the cut points on each edge in order
// from corner j towards corner j + 1, the points inside and the chords.
struct TriangleCut {
  std::array<std::uint32_t, 3> corners{};
  std::array<std::vector<std::uint32_t>, 3> edge_points;
  std::vector<std::uint32_t> interior;
  std::vector<std::array<std::uint32_t, 2>> chords;
};

using Vec2 = Eigen::Vector2d;

double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Vec2 u = b - a, v = c - a;
  return u.x() * v.y() - u.y() * v.x();
}

bool runs(const Tri& t, std::uint32_t a, std::uint32_t b) {
  return (t[0] == a && t[1] == b) || (t[1] == a && t[2] == b) || (t[2] == a && t[0] == b);
}

std::string about(std::uint32_t triangle) {
  return "repaint_to_curves: triangle " + std::to_string(triangle);
}

// The cut triangle flattened into its own plane: the loop of corners and edge
// points, the interior points, and the graph of boundary pieces and chords.
struct PlanarGraph {
  std::vector<std::uint32_t> ids;  // local vertex -> output vertex id
  std::vector<Vec2> xy;
  std::vector<std::vector<int>> around;  // neighbours; counter-clockwise once sorted
  int loop = 0;                          // local vertices [0, loop) run round the triangle
  double length = 0.0;                   // longest edge, the scale of every tolerance

  bool adjacent(int a, int b) const {
    return std::find(around[a].begin(), around[a].end(), b) != around[a].end();
  }
  void connect(int a, int b) {
    if (a == b || adjacent(a, b)) return;
    around[a].push_back(b);
    around[b].push_back(a);
  }
  // A loop edge walked backwards: the outside of the triangle is on its left.
  bool outside(int from, int to) const {
    return from < loop && to < loop && from == (to + 1) % loop;
  }
};

PlanarGraph flatten(const std::vector<Vec3>& positions, const TriangleCut& cut,
                    std::uint32_t triangle) {
  PlanarGraph g;
  std::unordered_map<std::uint32_t, int> local;
  auto add = [&](std::uint32_t id) {
    if (!local.emplace(id, static_cast<int>(g.ids.size())).second) {
      throw std::logic_error(about(triangle) + ": point " + std::to_string(id) + " listed twice");
    }
    g.ids.push_back(id);
  };
  for (int j = 0; j < 3; ++j) {
    add(cut.corners[j]);
    for (const std::uint32_t p : cut.edge_points[j]) add(p);
  }
  g.loop = static_cast<int>(g.ids.size());
  for (const std::uint32_t p : cut.interior) add(p);

  const Vec3& a = positions[cut.corners[0]];
  const Vec3& b = positions[cut.corners[1]];
  const Vec3& c = positions[cut.corners[2]];
  const Vec3 normal = (b - a).cross(c - a);
  if (!(normal.norm() > 0.0)) throw InvalidInputError(about(triangle) + " has no area");
  // u, v and the normal form a right-handed frame, so counter-clockwise in
  // the plane is the triangle's own winding.
  const Vec3 u = (b - a).normalized();
  const Vec3 v = normal.normalized().cross(u);
  for (const std::uint32_t id : g.ids) {
    const Vec3 d = positions[id] - a;
    g.xy.emplace_back(d.dot(u), d.dot(v));
  }
  g.length = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});

  g.around.resize(g.ids.size());
  for (int i = 0; i < g.loop; ++i) g.connect(i, (i + 1) % g.loop);
  for (const auto& chord : cut.chords) {
    const auto from = local.find(chord[0]), to = local.find(chord[1]);
    if (from == local.end() || to == local.end()) {
      throw std::logic_error(about(triangle) + ": a chord ends at a point it does not have");
    }
    g.connect(from->second, to->second);
  }
  return g;
}

// Chords may share ends but must not cross or run through another point:
// either would make the pieces overlap.
void check_chords(const PlanarGraph& g, std::uint32_t triangle) {
  std::vector<std::array<int, 2>> chords;
  for (int a = 0; a < static_cast<int>(g.around.size()); ++a) {
    for (const int b : g.around[a]) {
      if (a < b && !(b < g.loop && (b == a + 1 || (a == 0 && b == g.loop - 1)))) {
        chords.push_back({a, b});
      }
    }
  }
  const double near = 1e-10 * g.length;
  for (const auto& [a, b] : chords) {
    const Vec2 &p = g.xy[a], &q = g.xy[b];
    const double span = (q - p).norm();
    for (int k = 0; k < static_cast<int>(g.xy.size()); ++k) {
      if (k == a || k == b) continue;
      const Vec2& x = g.xy[k];
      const double along = (x - p).dot(q - p) / (span * span);
      if (along > 0.0 && along < 1.0 && std::abs(orient(p, q, x)) <= near * span) {
        throw InvalidInputError(about(triangle) + ": a curve runs through point " +
                                std::to_string(g.ids[k]) + " of another piece of curve");
      }
    }
  }
  for (std::size_t i = 0; i < chords.size(); ++i) {
    for (std::size_t j = i + 1; j < chords.size(); ++j) {
      const auto [a, b] = chords[i];
      const auto [c, d] = chords[j];
      if (a == c || a == d || b == c || b == d) continue;
      const double s1 = orient(g.xy[a], g.xy[b], g.xy[c]), s2 = orient(g.xy[a], g.xy[b], g.xy[d]);
      const double s3 = orient(g.xy[c], g.xy[d], g.xy[a]), s4 = orient(g.xy[c], g.xy[d], g.xy[b]);
      if (s1 * s2 < 0.0 && s3 * s4 < 0.0) {
        throw InvalidInputError(about(triangle) +
                                ": curves cross inside it (one crosses itself or another)");
      }
    }
  }
}

// Interior points left hanging (a curve that stops inside the triangle) would
// make pieces that are not simple polygons; they carry no boundary anyway.
void prune_dangling(PlanarGraph& g) {
  std::vector<int> queue;
  for (int i = g.loop; i < static_cast<int>(g.around.size()); ++i) {
    if (g.around[i].size() == 1) queue.push_back(i);
  }
  while (!queue.empty()) {
    const int i = queue.back();
    queue.pop_back();
    if (g.around[i].size() != 1) continue;
    const int j = g.around[i][0];
    g.around[i].clear();
    auto& other = g.around[j];
    other.erase(std::find(other.begin(), other.end(), i));
    if (j >= g.loop && other.size() == 1) queue.push_back(j);
  }
}

void sort_counter_clockwise(PlanarGraph& g) {
  for (int i = 0; i < static_cast<int>(g.around.size()); ++i) {
    const Vec2 o = g.xy[i];
    std::sort(g.around[i].begin(), g.around[i].end(), [&](int a, int b) {
      return std::atan2(g.xy[a].y() - o.y(), g.xy[a].x() - o.x()) <
             std::atan2(g.xy[b].y() - o.y(), g.xy[b].x() - o.x());
    });
  }
}

// Every bounded face of the graph, counter-clockwise: leaving each vertex by
// the edge just clockwise of the one we came in on keeps the face on the left.
std::vector<std::vector<int>> faces_of(const PlanarGraph& g, std::uint32_t triangle) {
  std::vector<std::vector<char>> used(g.around.size());
  std::size_t half_edges = 0;
  for (std::size_t i = 0; i < g.around.size(); ++i) {
    used[i].assign(g.around[i].size(), 0);
    half_edges += g.around[i].size();
  }
  std::vector<std::vector<int>> faces;
  for (int start = 0; start < static_cast<int>(g.around.size()); ++start) {
    for (std::size_t k0 = 0; k0 < g.around[start].size(); ++k0) {
      if (used[start][k0] || g.outside(start, g.around[start][k0])) continue;
      std::vector<int> face;
      int at = start;
      std::size_t k = k0;
      do {
        if (used[at][k] || face.size() > half_edges || g.outside(at, g.around[at][k])) {
          throw InvalidInputError(about(triangle) + ": the curves cut it into overlapping pieces");
        }
        used[at][k] = 1;
        face.push_back(at);
        const int to = g.around[at][k];
        const auto& back = g.around[to];
        const auto j =
            static_cast<std::size_t>(std::find(back.begin(), back.end(), at) - back.begin());
        k = (j + back.size() - 1) % back.size();
        at = to;
      } while (at != start || k != k0);
      double twice_area = 0.0;
      for (std::size_t i = 0; i < face.size(); ++i) {
        const Vec2 &p = g.xy[face[i]], &q = g.xy[face[(i + 1) % face.size()]];
        twice_area += p.x() * q.y() - q.x() * p.y();
      }
      if (twice_area <= 0.0) {
        throw InvalidInputError(about(triangle) + ": a curve closes on itself inside it");
      }
      faces.push_back(std::move(face));
    }
  }
  return faces;
}

// x lies in triangle (a, b, c) or within `eps` of it (a distance).
bool inside_or_near(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& x, double eps) {
  return orient(a, b, x) >= -eps * (b - a).norm() && orient(b, c, x) >= -eps * (c - b).norm() &&
         orient(c, a, x) >= -eps * (a - c).norm();
}

// The roundest ear of `poly`, or poly.size() when there is none. An ear is
// refused when it is flat or when another point lies in it or within `eps`
// of it, so collinear points on the sides and straight runs of curve are
// never skipped over by a new edge (no T-junctions, no overlaps).
std::size_t best_ear(const PlanarGraph& g, const std::vector<int>& poly, double eps) {
  const std::size_t n = poly.size();
  std::size_t best = n;
  double best_quality = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const int p = poly[(i + n - 1) % n], c = poly[i], q = poly[(i + 1) % n];
    const Vec2 &xp = g.xy[p], &xc = g.xy[c], &xq = g.xy[q];
    const double twice_area = orient(xp, xc, xq);
    if (twice_area <= eps * (xq - xp).norm() || twice_area <= 0.0) continue;
    const bool blocked = std::any_of(poly.begin(), poly.end(), [&](int other) {
      return other != p && other != c && other != q && inside_or_near(xp, xc, xq, g.xy[other], eps);
    });
    if (blocked) continue;
    const double quality =
        twice_area / ((xc - xp).squaredNorm() + (xq - xc).squaredNorm() + (xp - xq).squaredNorm());
    if (quality > best_quality) {
      best_quality = quality;
      best = i;
    }
  }
  return best;
}

// Ear clipping of one face; the roundest ear goes first, which keeps slivers
// out where the face allows. Points closer than ~1e-10 of the triangle to a
// line count as on it; only when that leaves no ear are exact tests used.
void clip_ears(const PlanarGraph& g, std::vector<int> poly, std::vector<Tri>& out,
               std::uint32_t triangle) {
  while (poly.size() > 3) {
    const std::size_t n = poly.size();
    std::size_t ear = best_ear(g, poly, 1e-10 * g.length);
    if (ear == n) ear = best_ear(g, poly, 0.0);
    if (ear == n) {
      throw InvalidInputError(about(triangle) +
                              ": the curves leave a piece that cannot be split (they touch there)");
    }
    out.push_back({g.ids[poly[(ear + n - 1) % n]], g.ids[poly[ear]], g.ids[poly[(ear + 1) % n]]});
    poly.erase(poly.begin() + static_cast<std::ptrdiff_t>(ear));
  }
  if (!(orient(g.xy[poly[0]], g.xy[poly[1]], g.xy[poly[2]]) > 0.0)) {
    throw InvalidInputError(about(triangle) + ": the curves leave a piece with no area");
  }
  out.push_back({g.ids[poly[0]], g.ids[poly[1]], g.ids[poly[2]]});
}

// Triangles tiling the cut triangle, wound like its corners, using every
// point and having every chord as an edge.
std::vector<Tri> split_triangle(const std::vector<Vec3>& positions, const TriangleCut& cut,
                                std::uint32_t triangle) {
  PlanarGraph g = flatten(positions, cut, triangle);
  check_chords(g, triangle);
  prune_dangling(g);
  sort_counter_clockwise(g);
  std::vector<Tri> out;
  for (const std::vector<int>& face : faces_of(g, triangle)) clip_ears(g, face, out, triangle);
  return out;
}

}  // namespace

std::vector<std::uint32_t> CutPlan::ordered_edge_points(std::uint32_t from,
                                                        std::uint32_t to) const {
  std::vector<std::uint32_t> out{std::min(from, to)};
  if (const auto it = edge_points.find(edge_key(from, to)); it != edge_points.end()) {
    for (const auto& [t, id] : it->second) out.push_back(id);
  }
  out.push_back(std::max(from, to));
  if (from > to) std::reverse(out.begin(), out.end());
  return out;
}

namespace {

// The output while it is put together: which input triangles were replaced
// by their pieces, and the pieces around each vertex, so that neighbours can
// be found without an adjacency structure over the whole output.
struct Assembly {
  const VertexFans& fans;
  std::uint32_t input_vertices;
  RepaintResult result;
  std::vector<std::uint8_t> replaced;
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> added_around;

  template <class F>
  void for_each_around(std::uint32_t v, F&& visit) const {
    if (v < input_vertices) {
      for (const std::uint32_t t : fans.of(v)) {
        if (!replaced[t]) visit(t);
      }
    }
    if (const auto it = added_around.find(v); it != added_around.end()) {
      for (const std::uint32_t t : it->second) visit(t);
    }
  }
};

std::vector<std::uint32_t> triangles_to_cut(const LeafMesh& in, const VertexFans& fans,
                                            const CutPlan& plan) {
  std::vector<std::uint32_t> out;
  for (const auto& [t, cut] : plan.cuts) out.push_back(t);
  for (const auto& [key, points] : plan.edge_points) {
    for (const std::uint32_t t : fans.of(high(key))) {
      if (has(in.mesh.triangles[t], low(key))) out.push_back(t);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

TriangleCut cut_of(const LeafMesh& in, const CutPlan& plan, std::uint32_t f) {
  TriangleCut cut;
  const Tri tri = in.mesh.triangles[f];
  cut.corners = tri;
  for (int j = 0; j < 3; ++j) {
    const std::vector<std::uint32_t> points = plan.ordered_edge_points(tri[j], tri[(j + 1) % 3]);
    cut.edge_points[j].assign(points.begin() + 1, points.end() - 1);
  }
  if (const auto it = plan.cuts.find(f); it != plan.cuts.end()) {
    cut.interior = it->second.interior;
    cut.chords = it->second.chords;
  }
  return cut;
}

// The input with every planned triangle replaced by its pieces: the first
// piece takes the triangle's slot, the rest go to the end, all keeping its
// material and base triangle for now.
Assembly assemble(const LeafMesh& in, const VertexFans& fans, const CutPlan& plan) {
  const TriangleMesh& mesh = in.mesh;
  Assembly a{fans, static_cast<std::uint32_t>(mesh.positions.size()), {}, {}, {}};
  LeafMesh& out = a.result.mesh;
  out.mesh.positions.reserve(mesh.positions.size() + plan.added.size());
  out.mesh.positions.insert(out.mesh.positions.end(), mesh.positions.begin(), mesh.positions.end());
  out.mesh.positions.insert(out.mesh.positions.end(), plan.added.begin(), plan.added.end());
  // Pieces first, so that the output's arrays are allocated once.
  const std::vector<std::uint32_t> split = triangles_to_cut(in, fans, plan);
  std::vector<std::vector<Tri>> pieces(split.size());
  std::size_t size = mesh.triangles.size();
  for (std::size_t i = 0; i < split.size(); ++i) {
    pieces[i] = split_triangle(out.mesh.positions, cut_of(in, plan, split[i]), split[i]);
    size += pieces[i].size() - 1;
  }
  out.mesh.triangles.reserve(size);
  out.mesh.triangles.insert(out.mesh.triangles.end(), mesh.triangles.begin(), mesh.triangles.end());
  out.materials.reserve(size);
  out.materials.insert(out.materials.end(), in.materials.begin(), in.materials.end());
  out.base_of.reserve(size);
  out.base_of.insert(out.base_of.end(), in.base_of.begin(), in.base_of.end());
  a.replaced.assign(mesh.triangles.size(), 0);
  for (std::size_t i = 0; i < split.size(); ++i) {
    const std::uint32_t f = split[i];
    for (std::size_t k = 0; k < pieces[i].size(); ++k) {
      auto slot = static_cast<std::uint32_t>(out.mesh.triangles.size());
      if (k == 0) {
        slot = f;
        out.mesh.triangles[f] = pieces[i][0];
      } else {
        out.mesh.triangles.push_back(pieces[i][k]);
        out.materials.push_back(in.materials[f]);
        out.base_of.push_back(in.base_of[f]);
      }
      for (const std::uint32_t v : pieces[i][k]) a.added_around[v].push_back(slot);
    }
    a.replaced[f] = 1;
  }
  a.result.cut_triangles = split.size();
  return a;
}

// Every triangle beside a curve takes the material on its side and hands it
// on across non-curve edges to every triangle of another material: the strip
// between the old staircase and the curve. Triangles already of that
// material end the flood, so it stays near the curves.
void repaint(Assembly& a, const CutPlan& plan) {
  LeafMesh& out = a.result.mesh;
  std::unordered_map<std::uint32_t, Material> beside;
  for (const auto& [key, m] : plan.left_of) {
    const std::uint32_t from = high(key), to = low(key);
    a.for_each_around(from, [&](std::uint32_t t) {
      if (!runs(out.mesh.triangles[t], from, to)) return;
      const auto [it, fresh] = beside.emplace(t, m);
      if (!fresh && it->second != m) {
        throw InvalidInputError("repaint_to_curves: the curves give the piece at " +
                                where(out.mesh.positions[from]) +
                                " two materials (they cross there)");
      }
    });
  }
  std::vector<std::uint32_t> queue;
  for (const auto& [t, m] : beside) {
    out.materials[t] = m;
    queue.push_back(t);
  }
  std::sort(queue.begin(), queue.end());
  std::unordered_set<std::uint32_t> reached(queue.begin(), queue.end());
  for (std::size_t next = 0; next < queue.size(); ++next) {
    const std::uint32_t t = queue[next];
    const Tri tri = out.mesh.triangles[t];
    const Material m = out.materials[t];
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t from = tri[j], to = tri[(j + 1) % 3];
      if (plan.left_of.count(pair_key(from, to))) continue;
      a.for_each_around(from, [&](std::uint32_t n) {
        if (n == t || out.materials[n] == m || !has(out.mesh.triangles[n], to)) return;
        if (!reached.insert(n).second) return;
        out.materials[n] = m;
        queue.push_back(n);
      });
    }
  }
}

}  // namespace

RepaintResult cut_and_repaint(const LeafMesh& in, const VertexFans& fans, const CutPlan& plan) {
  Assembly a = assemble(in, fans, plan);
  repaint(a, plan);
  return std::move(a.result);
}

}  // namespace shotpaint::repaint_detail
