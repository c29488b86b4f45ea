#include "split_cases.h"

#include "shotpaint/geometry/errors.h"
#include "shotpaint/samples/toothbrush.h"

namespace shotpaint::bench {
namespace {

// A straight row of `count` points from `from` to `to`.
std::vector<Vec3> row(const Vec3& from, const Vec3& to, int count) {
  std::vector<Vec3> out;
  for (int k = 0; k < count; ++k) out.push_back(from + (to - from) * (double(k) / (count - 1)));
  return out;
}

std::vector<SplitCase> make_cases() {
  const std::filesystem::path step_dir = SHOTPAINT_OCCT_DATA "/step";
  std::vector<SplitCase> cases;
  // The tests' thumb pad: a 20 mm stroke along the top of the grip, well
  // away from the loft's seam; the CLI's default skin of 1.5 mm.
  const double grip = toothbrush_grip_x();
  cases.push_back({"toothbrush",
                   {},
                   "thumb pad on top of the grip (the loft's B-spline side face), 20 mm stroke "
                   "along x, R 4 mm",
                   row({grip - 10.0, 0.0, 30.0}, {grip + 10.0, 0.0, 30.0}, 11),
                   4.0,
                   1.5});
  // A 10 mm screw shank (cylinder R 5, axis along z at x -17.9, y -0.83): a
  // grip pad on its -x side, opposite the cylinder's seam, 7 mm along the axis.
  cases.push_back({"screw", step_dir / "screw.step",
                   "grip pad on the shank's cylinder (face 7, R 5), -x side, 7 mm stroke along "
                   "the axis, R 2.5",
                   row({-27.9, -0.83, -20.0}, {-27.9, -0.83, -13.0}, 8), 2.5, 1.0});
  // A link rod (5 x 1.6 x 2 units): a pad on the -y side of its web (face 23,
  // a B-spline surface 0.75 tall; the web is ~0.5 thick), 0.5 along x.
  cases.push_back({"linkrods", step_dir / "linkrods.step",
                   "pad on the web's -y side (face 23, B-spline), 0.5 stroke along x, R 0.2",
                   row({5.55, 2.3, 0.97}, {6.05, 2.3, 0.97}, 6), 0.2, 0.1});
  return cases;
}

}  // namespace

const std::vector<SplitCase>& split_cases() {
  static const std::vector<SplitCase> cases = make_cases();
  return cases;
}

BrepPart load_case_part(const SplitCase& c) {
  BrepPart part = c.file.empty() ? make_toothbrush_part() : read_brep_part(c.file);
  require_valid_solids(part, c.name);
  return part;
}

Stroke case_stroke(const SplitCase& c, const PaintedMesh& painted) {
  Stroke stroke{0, {}};
  for (std::size_t k = 0; k < c.above.size(); ++k) {
    StrokeSample s;
    s.t = double(k);
    s.position = painted.surface().closest_point(c.above[k]).point;
    s.radius = c.radius;
    s.material = 1;
    stroke.samples.push_back(s);
  }
  return stroke;
}

std::unique_ptr<PaintedMesh> paint_case(const SplitCase& c, const TessellatedPart& mesh) {
  auto painted = std::make_unique<PaintedMesh>(mesh.mesh);
  painted->paint_stroke(case_stroke(c, *painted));
  painted->settle();
  return painted;
}

}  // namespace shotpaint::bench
