// The toothbrush is a smooth loft through elliptical sections
// (export/cad/section_loft.h); this file holds only its measurements.
#include "shotpaint/samples/toothbrush.h"

#include <cmath>
#include <string>
#include <vector>

#include "shotpaint/export/cad/section_loft.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

// Stations along the handle, as fractions of the length: half-width (y),
// half-height (z) and the height of the section's centre, in mm at scale 1.
struct Station {
  double at, half_width, half_height, lift;
};
constexpr Station kStations[] = {
    {0.00, 6.0, 4.5, 0.0},   // butt end
    {0.16, 8.0, 6.0, 0.6},   //
    {0.37, 9.5, 7.0, 1.6},   // the grip
    {0.58, 7.0, 5.0, 1.2},   //
    {0.79, 3.8, 3.0, 0.0},   // neck
    {0.92, 5.5, 3.2, -0.6},  // head
    {1.00, 5.0, 3.0, -0.6},  // tip
};
constexpr double kGripAt = 0.37;

void check(const ToothbrushOptions& o) {
  if (!(o.length_mm > 0.0) || !std::isfinite(o.length_mm)) {
    throw InvalidInputError("toothbrush: the length must be a positive number, got " +
                            std::to_string(o.length_mm));
  }
  if (!(o.scale > 0.0) || !std::isfinite(o.scale)) {
    throw InvalidInputError("toothbrush: the scale must be a positive number, got " +
                            std::to_string(o.scale));
  }
}

// A stroke along the handle's length at the grip, its samples put on the
// tessellation from straight above (side > 0) or below.
Stroke grip_stroke(const PaintedMesh& mesh, long id, double side, double half_length, double radius,
                   Material material) {
  const double x0 = toothbrush_grip_x();
  Stroke stroke{id, {}};
  const int samples = 2 * static_cast<int>(std::ceil(half_length)) + 1;
  for (int k = 0; k < samples; ++k) {
    StrokeSample s;
    s.t = 0.02 * k;
    const double x = x0 - half_length + 2.0 * half_length * k / (samples - 1);
    // Straight down onto the top (or up onto the bottom): seen from far
    // away, the closest point slides along the facets; from just above the
    // surface it stays on the line y = 0.
    const Vec3 far = mesh.surface().closest_point(Vec3(x, 0.0, 40.0 * side)).point;
    s.position = mesh.surface().closest_point(Vec3(x, 0.0, far.z() + 0.05 * side)).point;
    s.radius = radius;
    s.material = material;
    stroke.samples.push_back(s);
  }
  return stroke;
}

}  // namespace

MaterialTable toothbrush_materials() {
  MaterialTable m;
  m.set({0, "PP substrate", {236, 236, 228}});
  m.set({1, "TPE grip", {32, 96, 192}});
  m.set({2, "TPE soft-touch", {230, 120, 40}});
  return m;
}

std::vector<Stroke> toothbrush_grip_strokes(const PaintedMesh& painted) {
  return {grip_stroke(painted, 0, +1.0, 16.0, 5.0, 1), grip_stroke(painted, 1, -1.0, 11.0, 4.0, 2)};
}

double toothbrush_grip_x(const ToothbrushOptions& options) {
  check(options);
  return kGripAt * options.length_mm;
}

BrepPart make_toothbrush_part(const ToothbrushOptions& options) {
  check(options);
  std::vector<EllipticalSection> sections;
  for (const Station& s : kStations) {
    sections.push_back({s.at * options.length_mm, s.half_width * options.scale,
                        s.half_height * options.scale, s.lift * options.scale});
  }
  return loft_elliptical_sections(sections, "toothbrush");
}

}  // namespace shotpaint
