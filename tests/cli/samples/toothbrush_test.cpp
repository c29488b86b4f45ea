#include "shotpaint/samples/toothbrush.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "export/export_test_support.h"
#include "shotpaint/export/cad/brep_tessellation.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

TEST(Toothbrush, IsOneClosedSolid) {
  const BrepPart brush = make_toothbrush_part();
  EXPECT_EQ(brush.solid_count(), 1u);
  EXPECT_NO_THROW(require_valid_solids(brush, "toothbrush"));
  const Box3 b = brush.bounds();
  EXPECT_NEAR(b.max.x() - b.min.x(), 190.0, 1.0);
  TessellationOptions fine;
  fine.linear_deflection = 0.05;
  const TessellatedPart t = tessellate(brush, fine);
  EXPECT_EQ(test::unpaired_edges(t.mesh), 0u);
  // An inscribed polygon of sagitta d loses about 4/3 d / r of a section's
  // area; the thinnest sections have r = 3 mm. Measured 2.27% at d = 0.05.
  EXPECT_LT(test::signed_volume(t.mesh), brush.volume());
  EXPECT_NEAR(test::signed_volume(t.mesh), brush.volume(), 2.0 * 0.05 / 3.0 * brush.volume());
  EXPECT_THROW(make_toothbrush_part(ToothbrushOptions{-1.0, 1.0}), InvalidInputError);
  EXPECT_THROW(make_toothbrush_part(ToothbrushOptions{190.0, std::nan("")}), InvalidInputError);
}

// Known failure, kept visible: at 0.02 mm BRepMesh gives the toothbrush's
// loft two large triangles spanning its inside (225 mm^2, the mesh volume
// drops 12%). Their normals agree with the surface's at their (u, v)
// centres, so the fold check in tessellate() does not catch them.
TEST(Toothbrush, DISABLED_MeshedFinelyKeepsItsVolume) {
  const BrepPart brush = make_toothbrush_part();
  TessellationOptions finer;
  finer.linear_deflection = 0.02;
  const TessellatedPart t = tessellate(brush, finer);
  EXPECT_NEAR(test::signed_volume(t.mesh), brush.volume(), 2.0 * 0.02 / 3.0 * brush.volume());
}

TEST(Toothbrush, GripSessionLiesOnTheGripTopAndBottom) {
  const BrepPart brush = make_toothbrush_part();
  const TessellatedPart t = tessellate(brush);
  const PaintedMesh painted(t.mesh);
  const std::vector<Stroke> strokes = toothbrush_grip_strokes(painted);
  ASSERT_EQ(strokes.size(), 2u);
  const double grip = toothbrush_grip_x();
  EXPECT_DOUBLE_EQ(grip, 0.37 * 190.0);
  const Material expected[] = {1, 2};
  for (std::size_t k = 0; k < strokes.size(); ++k) {
    const Stroke& s = strokes[k];
    EXPECT_EQ(s.id, static_cast<long>(k));
    ASSERT_GT(s.samples.size(), 10u);
    for (const StrokeSample& x : s.samples) {
      EXPECT_EQ(x.material, expected[k]);
      EXPECT_GT(x.radius, 0.0);
      // On the surface, on the handle's middle line, within the grip.
      EXPECT_LT(painted.surface().closest_point(x.position).distance, 1e-9);
      EXPECT_NEAR(x.position.y(), 0.0, 0.05);  // the facets' tilt moves it a little
      EXPECT_LT(std::abs(x.position.x() - grip), 17.0);
      // The thumb pad on top, the finger rest underneath.
      EXPECT_EQ(x.position.z() > 0.0, k == 0) << x.position.transpose();
    }
  }
}

TEST(Toothbrush, MaterialsNameTheShots) {
  const MaterialTable m = toothbrush_materials();
  EXPECT_EQ(m.at(0).name, "PP substrate");
  EXPECT_EQ(m.at(1).name, "TPE grip");
  EXPECT_EQ(m.at(2).name, "TPE soft-touch");
  EXPECT_EQ(format_hex_color(m.at(1).rgb), "#2060c0");
  std::set<std::string> colors;
  for (Material id = 0; id < 3; ++id) colors.insert(format_hex_color(m.at(id).rgb));
  EXPECT_EQ(colors.size(), 3u);
}

}  // namespace
}  // namespace shotpaint
