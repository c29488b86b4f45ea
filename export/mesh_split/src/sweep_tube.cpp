#include "sweep_tube.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <unordered_map>

#include "shotpaint/geometry/errors.h"

#include "halfedges.h"

namespace shotpaint {
namespace {

using Vec2 = Eigen::Vector2d;

// An orthonormal frame (u, v, d) with u x v = d: projecting along d onto
// (u, v) shows the loop as seen from +d, counter-clockwise staying so.
struct ViewFrame {
  Vec3 u, v;
  explicit ViewFrame(const Vec3& d) {
    const Vec3 seed = std::abs(d.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    u = (seed - seed.dot(d) * d).normalized();
    v = d.cross(u);
  }
  Vec2 operator()(const Vec3& p) const { return {p.dot(u), p.dot(v)}; }
};

std::vector<Vec2> project_loop(const std::vector<Vec3>& loop, const ViewFrame& frame) {
  std::vector<Vec2> out;
  out.reserve(loop.size());
  for (const Vec3& p : loop) out.push_back(frame(p));
  return out;
}

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double signed_area(const std::vector<Vec2>& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i)
    twice += cross2(polygon[i], polygon[(i + 1) % polygon.size()]);
  return 0.5 * twice;
}

bool inside_polygon(const std::vector<Vec2>& polygon, const Vec2& q) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

Vec3 vector_area(const std::vector<Vec3>& loop) {
  Vec3 twice = Vec3::Zero();
  for (std::size_t i = 0; i < loop.size(); ++i) twice += loop[i].cross(loop[(i + 1) % loop.size()]);
  return 0.5 * twice;
}

double loop_length(const std::vector<Vec3>& loop) {
  double length = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i)
    length += (loop[(i + 1) % loop.size()] - loop[i]).norm();
  return length;
}

struct BorderLoop {
  std::vector<Vec3> points;
  std::vector<Vec3> left_centroids;  // per edge, the centroid of the triangle on its left
};

// The closed loops of edges between a triangle of `left` and one of `right`,
// each walked along its left triangles' edges (so `left` lies on its left).
std::vector<BorderLoop> border_loops(const LeafMesh& painted, Material left, Material right) {
  const TriangleMesh& mesh = painted.mesh;
  std::unordered_map<std::uint64_t, std::uint32_t> owner;
  owner.reserve(mesh.triangles.size() * 3);
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t)
    for (int j = 0; j < 3; ++j)
      owner[directed_key(mesh.triangles[t][j], mesh.triangles[t][(j + 1) % 3])] = t;
  struct Edge {
    std::uint32_t to, triangle;
    bool used;
  };
  std::unordered_map<std::uint32_t, std::vector<Edge>> outgoing;
  std::vector<std::uint32_t> starts;
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    if (painted.materials[t] != left) continue;
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t a = mesh.triangles[t][j], b = mesh.triangles[t][(j + 1) % 3];
      const auto other = owner.find(directed_key(b, a));
      if (other == owner.end() || painted.materials[other->second] != right) continue;
      auto& edges = outgoing[a];
      if (edges.empty()) starts.push_back(a);
      edges.push_back({b, t, false});
    }
  }
  auto centroid = [&](std::uint32_t t) {
    const Tri& tri = mesh.triangles[t];
    return Vec3((mesh.positions[tri[0]] + mesh.positions[tri[1]] + mesh.positions[tri[2]]) / 3.0);
  };
  std::vector<BorderLoop> loops;
  for (std::uint32_t start : starts) {
    for (Edge& first : outgoing[start]) {
      if (first.used) continue;
      BorderLoop loop;
      std::uint32_t at = start;
      Edge* edge = &first;
      while (edge != nullptr) {
        edge->used = true;
        loop.points.push_back(mesh.positions[at]);
        loop.left_centroids.push_back(centroid(edge->triangle));
        at = edge->to;
        if (at == start) break;
        Edge* next = nullptr;
        for (Edge& e : outgoing[at])
          if (!e.used) next = &e;
        edge = next;
      }
      if (edge != nullptr && loop.points.size() >= 3) loops.push_back(std::move(loop));
    }
  }
  return loops;
}

// Majority over the loop's edges: does the triangle left of an edge lie
// inside the loop seen along d?
bool left_side_inside(const BorderLoop& loop, const Vec3& d) {
  const ViewFrame frame(d);
  const std::vector<Vec2> polygon = project_loop(loop.points, frame);
  int inside = 0;
  for (const Vec3& c : loop.left_centroids) inside += inside_polygon(polygon, frame(c)) ? 1 : -1;
  return inside >= 0;
}

double distance_to_loop(const std::vector<Vec3>& curve, const std::vector<Vec3>& loop) {
  double sum = 0.0;
  const std::size_t step = std::max<std::size_t>(1, curve.size() / 8);
  for (std::size_t i = 0; i < curve.size(); i += step) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& p : loop) best = std::min(best, (p - curve[i]).squaredNorm());
    sum += std::sqrt(best);
  }
  return sum;
}

std::string describe(int index, const SmoothBoundary& curve, const MaterialTable& materials) {
  std::ostringstream out;
  out << "curve " << index << " (between '" << materials.at(curve.traced.left).name << "' and '"
      << materials.at(curve.traced.right).name << "')";
  return out.str();
}

Vec3 unit_or_throw(const Vec3& sum, double scale, const std::string& what) {
  const double norm = sum.norm();
  if (!(norm > 1e-12 * scale))
    throw InvalidInputError(
        "cut-through: " + what +
        " encloses no area along its mean normal (a band around the part?); give a cut direction");
  return sum / norm;
}

// Ear clipping of a counter-clockwise simple polygon; the triangles index it.
std::vector<Tri> triangulate_polygon(const std::vector<Vec2>& polygon) {
  const std::size_t n = polygon.size();
  std::vector<std::uint32_t> prev(n), next(n);
  for (std::size_t i = 0; i < n; ++i) {
    prev[i] = static_cast<std::uint32_t>((i + n - 1) % n);
    next[i] = static_cast<std::uint32_t>((i + 1) % n);
  }
  double extent = 0.0;
  for (const Vec2& p : polygon) extent = std::max(extent, (p - polygon[0]).norm());
  const double min_area = 1e-14 * extent * extent;
  auto is_ear = [&](std::uint32_t b) {
    const std::uint32_t a = prev[b], c = next[b];
    const Vec2 &pa = polygon[a], &pb = polygon[b], &pc = polygon[c];
    if (cross2(pb - pa, pc - pb) <= min_area) return false;
    for (std::uint32_t q = next[c]; q != a; q = next[q]) {
      const Vec2& p = polygon[q];
      if (p == pa || p == pb || p == pc) continue;
      if (cross2(pb - pa, p - pa) >= 0.0 && cross2(pc - pb, p - pb) >= 0.0 &&
          cross2(pa - pc, p - pc) >= 0.0)
        return false;
    }
    return true;
  };
  std::vector<Tri> triangles;
  std::size_t remaining = n;
  std::uint32_t current = 0;
  std::size_t misses = 0;
  while (remaining > 3) {
    if (is_ear(current)) {
      triangles.push_back({prev[current], current, next[current]});
      next[prev[current]] = next[current];
      prev[next[current]] = prev[current];
      current = prev[current];
      --remaining;
      misses = 0;
    } else {
      current = next[current];
      if (++misses > remaining)
        throw InvalidInputError(
            "seen along the cut direction the curve crosses itself or doubles back");
    }
  }
  triangles.push_back({prev[current], current, next[current]});
  return triangles;
}

}  // namespace

std::vector<CutRegion> plan_cut_regions(const std::vector<SmoothBoundary>& curves,
                                        const LeafMesh& painted, const Vec3& direction,
                                        const MaterialTable& materials) {
  if (curves.empty())
    throw InvalidInputError(
        "cut-through needs the painted regions' boundary curves; none were given");
  const bool fixed = direction.squaredNorm() > 0.0;
  const Vec3 fixed_direction = fixed ? Vec3(direction.normalized()) : Vec3::UnitZ();
  std::map<std::pair<Material, Material>, std::vector<BorderLoop>> loops_of_pair;
  std::vector<BorderLoop> loops(curves.size());
  std::vector<Vec3> areas(curves.size());
  std::vector<double> scale(curves.size());
  std::vector<bool> is_hole(curves.size());
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const SmoothBoundary& curve = curves[k];
    const std::string name = describe(static_cast<int>(k), curve, materials);
    if (!curve.traced.closed) {
      const Vec3 end = curve.points.empty() ? Vec3::Zero() : curve.points.back();
      std::ostringstream out;
      out << "cut-through needs closed boundary curves: " << name << " is open (it ends at ("
          << end.x() << ", " << end.y() << ", " << end.z()
          << "), where three regions meet or the surface ends)";
      throw InvalidInputError(out.str());
    }
    if (curve.points.size() < 3)
      throw InvalidInputError("cut-through: " + name + " has fewer than 3 points");
    const auto pair = std::make_pair(curve.traced.left, curve.traced.right);
    auto found = loops_of_pair.find(pair);
    if (found == loops_of_pair.end())
      found = loops_of_pair.emplace(pair, border_loops(painted, pair.first, pair.second)).first;
    double best = std::numeric_limits<double>::infinity();
    for (const BorderLoop& loop : found->second) {
      const double distance = distance_to_loop(curve.points, loop.points);
      if (distance < best) {
        best = distance;
        loops[k] = loop;
      }
    }
    if (loops[k].points.empty())
      throw InvalidInputError("cut-through: no closed border of the painted mesh follows " + name +
                              "; repaint the mesh to its curves first");
    areas[k] = vector_area(loops[k].points);
    scale[k] = std::pow(loop_length(loops[k].points), 2);
    const Vec3 d = fixed ? fixed_direction : unit_or_throw(areas[k], scale[k], name);
    if (fixed &&
        !(std::abs(signed_area(project_loop(loops[k].points, ViewFrame(d)))) > 1e-12 * scale[k]))
      throw InvalidInputError("cut-through: " + name +
                              " encloses no area seen along the cut direction");
    is_hole[k] = !left_side_inside(loops[k], d);
  }

  std::vector<CutRegion> regions;
  std::vector<Vec3> area_sums;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    if (is_hole[k]) continue;
    CutRegion region;
    region.material = curves[k].traced.left;
    region.outer_curve = static_cast<int>(k);
    region.outer = loops[k].points;
    regions.push_back(std::move(region));
    area_sums.push_back(areas[k]);
  }
  for (std::size_t h = 0; h < curves.size(); ++h) {
    if (!is_hole[h]) continue;
    // The hole belongs to the smallest outer loop of its material around it.
    const Material m = curves[h].traced.left;
    int best = -1;
    double best_area = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < regions.size(); ++r) {
      if (regions[r].material != m || regions[r].outer_curve < 0) continue;
      const Vec3& area = areas[static_cast<std::size_t>(regions[r].outer_curve)];
      const ViewFrame frame(fixed ? fixed_direction : Vec3(area.normalized()));
      if (inside_polygon(project_loop(regions[r].outer, frame), frame(loops[h].points[0])) &&
          area.norm() < best_area) {
        best = static_cast<int>(r);
        best_area = area.norm();
      }
    }
    if (best < 0) {
      // No outer loop: the region is all of the surface but its holes.
      for (std::size_t r = 0; r < regions.size(); ++r)
        if (regions[r].outer_curve < 0 && regions[r].material == m) best = static_cast<int>(r);
      if (best < 0) {
        regions.emplace_back();
        regions.back().material = m;
        area_sums.push_back(Vec3::Zero());
        best = static_cast<int>(regions.size() - 1);
      }
    }
    CutRegion& region = regions[static_cast<std::size_t>(best)];
    region.hole_curves.push_back(static_cast<int>(h));
    region.holes.push_back(loops[h].points);
    area_sums[static_cast<std::size_t>(best)] += areas[h];
  }
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const int first =
        regions[r].outer_curve >= 0 ? regions[r].outer_curve : regions[r].hole_curves.front();
    const auto f = static_cast<std::size_t>(first);
    regions[r].direction =
        fixed ? fixed_direction
              : unit_or_throw(area_sums[r], scale[f],
                              "the region of '" + materials.at(regions[r].material).name +
                                  "' bounded by " + describe(first, curves[f], materials));
  }
  std::stable_sort(regions.begin(), regions.end(),
                   [](const CutRegion& a, const CutRegion& b) { return a.material > b.material; });
  return regions;
}

TriangleMesh build_sweep_tube(const std::vector<Vec3>& loop, const Vec3& direction, double low,
                              double high, double layer) {
  const ViewFrame frame(direction);
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : loop) centroid += p;
  centroid /= static_cast<double>(loop.size());

  // Points that coincide seen along the sweep add nothing to the walls.
  std::vector<Vec3> points;
  std::vector<Vec2> polygon;
  double extent = 0.0;
  for (const Vec3& p : loop) extent = std::max(extent, (p - centroid).norm());
  for (const Vec3& p : loop) {
    const Vec2 q = frame(p);
    if (!polygon.empty() && (q - polygon.back()).norm() <= 1e-12 * extent) continue;
    points.push_back(p);
    polygon.push_back(q);
  }
  while (polygon.size() > 1 && (polygon.front() - polygon.back()).norm() <= 1e-12 * extent) {
    polygon.pop_back();
    points.pop_back();
  }
  if (polygon.size() < 3)
    throw InvalidInputError("seen along the cut direction the curve encloses no area");
  if (signed_area(polygon) < 0.0) {
    std::reverse(points.begin(), points.end());
    std::reverse(polygon.begin(), polygon.end());
  }
  const std::vector<Tri> cap = triangulate_polygon(polygon);

  // Each column runs from the bottom cap to the top one through its loop
  // point, in steps of at most `layer`: long wall triangles would have boxes
  // that overlap much of the part, which corefinement pays for.
  const auto steps = static_cast<int>(std::clamp(std::ceil((high - low) / layer), 1.0, 4096.0));
  const double step = (high - low) / steps;
  TriangleMesh tube;
  std::vector<std::vector<std::uint32_t>> columns(points.size());
  std::vector<std::vector<double>> heights(points.size());
  std::vector<std::size_t> on_loop(points.size());  // where the loop point sits in its column
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double own = points[i].dot(direction);
    auto add = [&](double h, const Vec3& p) {
      columns[i].push_back(static_cast<std::uint32_t>(tube.positions.size()));
      heights[i].push_back(h);
      tube.positions.push_back(p);
    };
    bool placed = false;
    for (int k = 0; k <= steps; ++k) {
      const double h = k == steps ? high : low + k * step;
      if (!placed && h >= own) {
        if (k == 0) throw InvalidInputError("the curve reaches past the cut's end");
        on_loop[i] = columns[i].size();
        add(own, points[i]);
        placed = true;
        if (h - own < 1e-9 * step && k < steps) continue;
      }
      add(h, points[i] + (h - own) * direction);
    }
    if (!placed) throw InvalidInputError("the curve reaches past the cut's end");
  }
  // Strips between neighbouring columns, below and above the loop apart, so
  // that the loop's own edges are edges of the tube.
  auto strip = [&](std::size_t i, std::size_t j, std::size_t ia, std::size_t a_end, std::size_t ib,
                   std::size_t b_end) {
    const auto &a = columns[i], &b = columns[j];
    while (ia < a_end || ib < b_end) {
      if (ia == a_end || (ib < b_end && heights[j][ib + 1] <= heights[i][ia + 1])) {
        tube.triangles.push_back({a[ia], b[ib], b[ib + 1]});
        ++ib;
      } else {
        tube.triangles.push_back({a[ia], b[ib], a[ia + 1]});
        ++ia;
      }
    }
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t j = (i + 1) % points.size();
    strip(i, j, 0, on_loop[i], 0, on_loop[j]);
    strip(i, j, on_loop[i], columns[i].size() - 1, on_loop[j], columns[j].size() - 1);
  }
  for (const Tri& t : cap) {
    tube.triangles.push_back({columns[t[0]].back(), columns[t[1]].back(), columns[t[2]].back()});
    tube.triangles.push_back({columns[t[2]].front(), columns[t[1]].front(), columns[t[0]].front()});
  }
  return tube;
}

}  // namespace shotpaint
