#include "shotpaint/haptics/stylus_paths.h"

#include <cmath>

namespace shotpaint::haptics {
namespace {

void check(const StylusPathOptions& o) {
  for (double x : {o.press_depth, o.lift_height, o.approach_s}) {
    if (!(x > 0.0) || !std::isfinite(x)) {
      throw InvalidInputError(
          "stylus path: the press depth, lift height and approach time must be positive");
    }
  }
  if (!(o.dwell_s >= 0.0) || !std::isfinite(o.dwell_s) || !(o.pass_s > 0.0) ||
      !std::isfinite(o.pass_s)) {
    throw InvalidInputError(
        "stylus path: the dwell time must not be negative, a pass must take some time");
  }
}

// The outward unit normal of the triangle nearest p.
Vec3 normal_near(const TriangleBvh& surface, const Vec3& p, Vec3* on_surface) {
  const SurfaceHit hit = surface.closest_point(p);
  const TriangleMesh& m = surface.mesh();
  const Tri& t = m.triangles[hit.triangle];
  const Vec3 n =
      (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]);
  *on_surface = hit.point;
  return n.norm() > 0.0 ? Vec3(n.normalized()) : Vec3::UnitZ();
}

}  // namespace

std::vector<Waypoint> stroke_across_top(const TriangleBvh& surface, const WorkspaceMapping& mapping,
                                        double stroke_s, const StylusPathOptions& o) {
  check(o);
  if (!(stroke_s > 0.0) || !std::isfinite(stroke_s)) {
    throw InvalidInputError("stylus path: the stroke must last a positive time");
  }
  const Box3 box = bounding_box(surface.mesh());
  // Just above the bounds, so that the nearest surface point is the one
  // below the probe rather than the highest point of the model.
  const double above = box.max.z() + 0.02 * box.diagonal();
  // Back and forth, a pass every pass_s seconds (at least one pass).
  const int passes = std::max(1, int(std::lround(stroke_s / o.pass_s)));
  const int kPoints = 50 * passes;
  std::vector<Waypoint> path;
  for (int k = 0; k <= kPoints; ++k) {
    // Pass k / 50, a fiftieth of the way per point; odd passes come back.
    const double along = double(k % 50) / 50.0;
    const double u = 0.1 + 0.8 * ((k / 50) % 2 == 0 ? along : 1.0 - along);
    const Vec3 probe(box.min.x() + u * (box.max.x() - box.min.x()),
                     0.5 * (box.min.y() + box.max.y()), above);
    Vec3 p;
    const Vec3 n = normal_near(surface, probe, &p);
    const double t = o.approach_s + stroke_s * k / kPoints;
    if (k == 0) {
      path.push_back({0.0, mapping.to_device(p + o.lift_height * n), 0});
    }
    path.push_back({t, mapping.to_device(p - o.press_depth * n), o.paint_buttons});
    if (k == kPoints) {
      path.push_back({t + o.dwell_s, mapping.to_device(p - o.press_depth * n), o.paint_buttons});
      path.push_back({t + o.dwell_s + 1e-9, mapping.to_device(p - o.press_depth * n), 0});
      path.push_back({t + o.dwell_s + o.approach_s, mapping.to_device(p + o.lift_height * n), 0});
    }
  }
  return path;
}

std::vector<Waypoint> replay_path(const std::vector<Stroke>& strokes, const TriangleBvh& surface,
                                  const WorkspaceMapping& mapping, const StylusPathOptions& o) {
  check(o);
  std::vector<Waypoint> path;
  double t0 = 0.0;
  bool first = true;
  for (const Stroke& s : strokes) {
    if (s.samples.empty()) continue;
    if (first) t0 = s.samples.front().t - o.approach_s, first = false;
    Vec3 p;
    Vec3 n = normal_near(surface, s.samples.front().position, &p);
    const double earliest = path.empty() ? 0.0 : path.back().t_s;
    const double start = std::max(s.samples.front().t - t0, earliest + o.approach_s);
    path.push_back({start - o.approach_s, mapping.to_device(p + o.lift_height * n), 0});
    for (const StrokeSample& x : s.samples) {
      n = normal_near(surface, x.position, &p);
      path.push_back(
          {std::max(x.t - t0, path.back().t_s + (path.back().buttons ? 0.0 : o.approach_s)),
           mapping.to_device(p - o.press_depth * n), o.paint_buttons});
    }
    path.push_back({path.back().t_s + o.dwell_s, path.back().position_m, o.paint_buttons});
    path.push_back({path.back().t_s + 1e-9, path.back().position_m, 0});
    path.push_back({path.back().t_s + o.approach_s, mapping.to_device(p + o.lift_height * n), 0});
  }
  if (path.empty()) throw InvalidInputError("stylus path: the session has no samples to replay");
  return path;
}

}  // namespace shotpaint::haptics
