#include "shotpaint/samples/handle_part.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "shotpaint/geometry/errors.h"

namespace shotpaint {

namespace {

// Shape of the handle. An exponent of 6 gives a boxy cross-section whose two
// top vertices sit at equal height, so the top face is flat and its triangles
// stay large; the taper makes the ends 30 % slimmer than the middle.
constexpr double kSuperellipseExponent = 6.0;
constexpr double kEndTaper = 0.3;
constexpr double kDomeFraction =
    0.15;  // how far the end caps bulge, relative to min(width, height)

// The bundled session (the paper's Fig. 8): a fine "S" and a coarse grip band.
constexpr Material kLetterMaterial = 1;
constexpr Material kGripMaterial = 2;
constexpr double kLetterRadiusMm = 0.35;
constexpr double kLetterHeightMm = 9.0;
constexpr double kLetterMinHeightMm = 6.0;
constexpr double kGripRadiusMm = 3.0;
constexpr double kGripSliceOffsetsMm[] = {-9.0, -4.5, 0.0, 4.5, 9.0};
constexpr double kDrawSpeedMmPerS = 20.0;
constexpr double kPauseBetweenStrokesS = 0.5;
// Samples lie well inside what the stroke files require (spacing <= radius / 2).
constexpr double kLetterSpacingMm = kLetterRadiusMm / 3.0;
constexpr double kGripSpacingMm = 1.0;

void check_options(const HandlePartOptions& options) {
  const auto positive = [](double value) { return std::isfinite(value) && value > 0.0; };
  if (!positive(options.length_mm) || !positive(options.width_mm) || !positive(options.height_mm)) {
    throw InvalidInputError("handle part: length, width and height must be finite and > 0");
  }
  if (options.segments_along < 1 || options.segments_along > 1000) {
    throw InvalidInputError("handle part: segments_along must be in 1..1000");
  }
  if (options.segments_around < 4 || options.segments_around > 1000) {
    throw InvalidInputError("handle part: segments_around must be in 4..1000");
  }
}

// sign(c) * |c|^(2/p): maps the unit circle onto a superellipse of exponent p.
double superellipse_coordinate(double c) {
  return std::copysign(std::pow(std::abs(c), 2.0 / kSuperellipseExponent), c);
}

Vec3 triangle_normal(const TriangleMesh& mesh, const Tri& tri) {
  const Vec3& a = mesh.positions[tri[0]];
  return (mesh.positions[tri[1]] - a).cross(mesh.positions[tri[2]] - a);
}

// ---- grip band: closed loops where the plane x = x0 cuts the surface --------

using EdgeKey = std::pair<std::uint32_t, std::uint32_t>;

EdgeKey edge_key(std::uint32_t a, std::uint32_t b) { return {std::min(a, b), std::max(a, b)}; }

// Interpolating from the key's fixed order makes both triangles sharing the
// edge produce the bit-identical point.
Vec3 crossing_point(const TriangleMesh& mesh, const EdgeKey& edge, double x0) {
  const Vec3& p = mesh.positions[edge.first];
  const Vec3& q = mesh.positions[edge.second];
  return p + (x0 - p.x()) / (q.x() - p.x()) * (q - p);
}

// Precondition: no vertex lies on the plane, so every cut triangle crosses it
// through exactly two edges.
std::vector<std::vector<Vec3>> section_loops(const TriangleMesh& mesh, double x0) {
  std::map<EdgeKey, std::vector<EdgeKey>>
      links;  // crossed edge -> the other crossed edge of each cut triangle
  for (const Tri& tri : mesh.triangles) {
    std::vector<EdgeKey> crossed;
    for (int j = 0; j < 3; ++j) {
      const double a = mesh.positions[tri[j]].x() - x0;
      const double b = mesh.positions[tri[(j + 1) % 3]].x() - x0;
      if ((a < 0.0) != (b < 0.0)) crossed.push_back(edge_key(tri[j], tri[(j + 1) % 3]));
    }
    if (crossed.size() != 2) continue;
    links[crossed[0]].push_back(crossed[1]);
    links[crossed[1]].push_back(crossed[0]);
  }

  std::vector<std::vector<Vec3>> loops;
  std::set<EdgeKey> visited;
  for (const auto& entry : links) {
    const EdgeKey& start = entry.first;
    if (visited.count(start) != 0) continue;
    std::vector<Vec3> loop;
    EdgeKey previous = start;
    EdgeKey current = start;
    do {
      const std::vector<EdgeKey>& next = links.at(current);
      if (next.size() != 2) {
        throw TopologyError(
            "default strokes: the part is not closed and manifold where the grip band goes");
      }
      visited.insert(current);
      loop.push_back(crossing_point(mesh, current, x0));
      // Step to the neighbour we did not come from (on the first step either will do).
      const EdgeKey step = (next[0] != previous || current == start) ? next[0] : next[1];
      previous = current;
      current = step;
    } while (current != start);
    loops.push_back(std::move(loop));
  }
  return loops;
}

// Orients the loop counter-clockwise seen from +x, starts it at its highest
// point, closes it, and resamples its segments; every sample stays on a
// segment, hence on one of the mesh's triangles.
std::vector<Vec3> grip_path(std::vector<Vec3> loop, double spacing) {
  double twice_area = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec3& p = loop[i];
    const Vec3& q = loop[(i + 1) % loop.size()];
    twice_area += p.y() * q.z() - q.y() * p.z();
  }
  if (twice_area < 0.0) std::reverse(loop.begin(), loop.end());
  const auto top = std::max_element(loop.begin(), loop.end(),
                                    [](const Vec3& a, const Vec3& b) { return a.z() < b.z(); });
  std::rotate(loop.begin(), top, loop.end());
  loop.push_back(loop.front());

  std::vector<Vec3> path{loop.front()};
  for (std::size_t i = 0; i + 1 < loop.size(); ++i) {
    const Vec3& p = loop[i];
    const Vec3& q = loop[i + 1];
    const int pieces = std::max(1, static_cast<int>(std::ceil((q - p).norm() / spacing)));
    for (int k = 1; k <= pieces; ++k) {
      path.push_back(k == pieces ? q : Vec3(p + (static_cast<double>(k) / pieces) * (q - p)));
    }
  }
  return path;
}

// ---- the "S": two stacked arcs drawn in the plane of one triangle -----------

// 2D outline (right, up) of an "S" of the given height centred on the origin;
// every point lies within height / 2 of the origin.
std::vector<Eigen::Vector2d> letter_s_outline(double height, double spacing) {
  const double c = height / 4.0;  // radius of each of the two stacked circles
  const double sweep = 4.0 * M_PI / 3.0;
  const int steps = static_cast<int>(std::ceil(sweep * c / spacing));
  std::vector<Eigen::Vector2d> outline;
  // Upper arc: from upper right, over the top and down the left to the middle.
  for (int k = 0; k <= steps; ++k) {
    const double angle = M_PI / 6.0 + sweep * k / steps;
    outline.emplace_back(c * std::cos(angle), c + c * std::sin(angle));
  }
  // Lower arc: from the middle down the right side and along the bottom to lower left.
  for (int k = 1; k <= steps; ++k) {
    const double angle = M_PI / 2.0 - sweep * k / steps;
    outline.emplace_back(c * std::cos(angle), -c + c * std::sin(angle));
  }
  return outline;
}

struct LetterSite {
  std::size_t triangle = 0;
  Vec3 incentre = Vec3::Zero();
  double inradius = 0.0;
};

// The upward-facing triangle with the largest inscribed circle that stays
// clear of the grip band's x range.
LetterSite choose_letter_site(const TriangleMesh& mesh, double band_min_x, double band_max_x) {
  LetterSite best;
  bool found = false;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Tri& tri = mesh.triangles[t];
    const Vec3 normal = triangle_normal(mesh, tri);
    if (normal.norm() == 0.0 || normal.normalized().z() < 0.9) continue;
    const Vec3& a = mesh.positions[tri[0]];
    const Vec3& b = mesh.positions[tri[1]];
    const Vec3& c = mesh.positions[tri[2]];
    const double la = (b - c).norm();
    const double lb = (c - a).norm();
    const double lc = (a - b).norm();
    const double perimeter = la + lb + lc;
    const Vec3 incentre = (la * a + lb * b + lc * c) / perimeter;
    const double inradius = normal.norm() / perimeter;  // 2 * area / perimeter
    const bool clear = incentre.x() + inradius < band_min_x || incentre.x() - inradius > band_max_x;
    if (clear && (!found || inradius > best.inradius)) {
      best = {t, incentre, inradius};
      found = true;
    }
  }
  if (!found)
    throw InvalidInputError(
        "default strokes: the part has no upward-facing triangle beside the grip band");
  return best;
}

Stroke letter_s_stroke(const TriangleMesh& mesh, const LetterSite& site, long id, double& time) {
  // Keep every sample 1.5 radii (plus a little) from the triangle's edges.
  const double reach = site.inradius - 1.5 * kLetterRadiusMm - 0.05;
  const double height = std::min(kLetterHeightMm, 2.0 * reach);
  if (height < kLetterMinHeightMm) {
    throw InvalidInputError(
        "default strokes: no upward-facing triangle is large enough for the S (inradius " +
        std::to_string(site.inradius) + " mm)");
  }
  const Vec3 normal = triangle_normal(mesh, mesh.triangles[site.triangle]).normalized();
  // Upright when the part is seen from above with +y pointing up.
  const Vec3 up = (Vec3::UnitY() - Vec3::UnitY().dot(normal) * normal).normalized();
  const Vec3 right = up.cross(normal);

  Stroke stroke{id, {}};
  for (const Eigen::Vector2d& point : letter_s_outline(height, kLetterSpacingMm)) {
    StrokeSample sample;
    sample.t = time;
    sample.position = site.incentre + point.x() * right + point.y() * up;
    sample.radius = kLetterRadiusMm;
    sample.material = kLetterMaterial;
    stroke.samples.push_back(sample);
    time += kLetterSpacingMm / kDrawSpeedMmPerS;
  }
  return stroke;
}

}  // namespace

TriangleMesh make_handle_part(const HandlePartOptions& options) {
  check_options(options);
  const int along = options.segments_along;
  const int around = options.segments_around;
  const double half_width = options.width_mm / 2.0;
  const double half_height = options.height_mm / 2.0;
  const double dome = std::min(kDomeFraction * std::min(options.width_mm, options.height_mm),
                               0.25 * options.length_mm);
  const double ring_end_x = options.length_mm / 2.0 - dome;

  TriangleMesh mesh;
  for (int i = 0; i <= along; ++i) {
    const double x = -ring_end_x + 2.0 * ring_end_x * i / along;
    const double scale = 1.0 - kEndTaper * (x / ring_end_x) * (x / ring_end_x);
    for (int k = 0; k < around; ++k) {
      // The half-step offset puts two vertices at equal height on top: a flat top face.
      const double angle = 2.0 * M_PI * (k + 0.5) / around;
      mesh.positions.emplace_back(x, scale * half_width * superellipse_coordinate(std::cos(angle)),
                                  scale * half_height * superellipse_coordinate(std::sin(angle)));
    }
  }
  const auto ring = [around](int i, int k) {
    return static_cast<std::uint32_t>(i * around + (k % around));
  };
  // Ring index k runs counter-clockwise seen from +x, so (k, k+1, next ring)
  // winds outward.
  for (int i = 0; i < along; ++i) {
    for (int k = 0; k < around; ++k) {
      mesh.triangles.push_back({ring(i, k), ring(i, k + 1), ring(i + 1, k + 1)});
      mesh.triangles.push_back({ring(i, k), ring(i + 1, k + 1), ring(i + 1, k)});
    }
  }
  const auto low_tip = static_cast<std::uint32_t>(mesh.positions.size());
  mesh.positions.emplace_back(-options.length_mm / 2.0, 0.0, 0.0);
  const auto high_tip = static_cast<std::uint32_t>(mesh.positions.size());
  mesh.positions.emplace_back(options.length_mm / 2.0, 0.0, 0.0);
  for (int k = 0; k < around; ++k) {
    mesh.triangles.push_back({low_tip, ring(0, k + 1), ring(0, k)});
    mesh.triangles.push_back({high_tip, ring(along, k), ring(along, k + 1)});
  }
  return mesh;
}

std::vector<Stroke> make_default_strokes(const TriangleMesh& part) {
  if (part.triangles.empty()) throw InvalidInputError("default strokes: the part has no triangles");
  const Box3 box = bounding_box(part);
  const double centre_x = (box.min.x() + box.max.x()) / 2.0;

  // A slice through a vertex would need special cases; nudge it off instead.
  std::vector<double> slices;
  for (double offset : kGripSliceOffsetsMm) {
    double x0 = centre_x + offset;
    const auto touches_vertex = [&part](double x) {
      return std::any_of(part.positions.begin(), part.positions.end(),
                         [x](const Vec3& p) { return std::abs(p.x() - x) < 1e-6; });
    };
    while (touches_vertex(x0)) x0 += 0.01;
    slices.push_back(x0);
  }
  const double band_gap = kGripRadiusMm + 2.0;
  const LetterSite site =
      choose_letter_site(part, slices.front() - band_gap, slices.back() + band_gap);

  std::vector<Stroke> strokes;
  double time = 0.0;
  strokes.push_back(letter_s_stroke(part, site, 0, time));
  for (double x0 : slices) {
    for (std::vector<Vec3>& loop : section_loops(part, x0)) {
      time += kPauseBetweenStrokesS;
      Stroke stroke{static_cast<long>(strokes.size()), {}};
      for (const Vec3& point : grip_path(std::move(loop), kGripSpacingMm)) {
        StrokeSample sample;
        sample.t = time;
        sample.position = point;
        sample.radius = kGripRadiusMm;
        sample.material = kGripMaterial;
        stroke.samples.push_back(sample);
        time += kGripSpacingMm / kDrawSpeedMmPerS;
      }
      strokes.push_back(std::move(stroke));
    }
  }
  return strokes;
}

}  // namespace shotpaint
