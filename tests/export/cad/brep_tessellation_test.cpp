#include "shotpaint/export/cad/brep_tessellation.h"

#include <gtest/gtest.h>

#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <GProp_GProps.hxx>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "export/export_test_support.h"
#include "occt_part.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

TEST(BrepTessellation, CylinderIsClosedOutwardAndNearItsVolume) {
  const BrepPart part = make_part(BRepPrimAPI_MakeCylinder(5.0, 20.0).Shape());
  TessellationOptions options;
  options.linear_deflection = 0.01;
  const TessellatedPart t = tessellate(part, options);
  ASSERT_EQ(t.face_of.size(), t.mesh.triangles.size());
  ASSERT_EQ(t.corner_uv.size(), t.mesh.triangles.size());
  EXPECT_EQ(test::unpaired_edges(t.mesh), 0u);  // closed and consistently oriented
  const double exact = M_PI * 25.0 * 20.0;
  EXPECT_GT(test::signed_volume(t.mesh), 0.0);  // outward
  // Inscribed polygons lose at most the sagitta band: 2 * deflection / r of the area.
  EXPECT_NEAR(test::signed_volume(t.mesh), exact, exact * 2.0 * options.linear_deflection / 5.0);
  // Every face is used (side and two caps).
  std::map<std::uint32_t, int> per_face;
  for (std::uint32_t f : t.face_of) ++per_face[f];
  EXPECT_EQ(per_face.size(), part.face_count());
}

TEST(BrepTessellation, FacePointsLieOnTheExactSurface) {
  const BrepPart part = make_part(BRepPrimAPI_MakeSphere(10.0).Shape());
  const TessellatedPart t = tessellate(part);
  EXPECT_EQ(test::unpaired_edges(t.mesh), 0u);
  double worst_mesh = 0.0, worst_exact = 0.0;
  for (std::uint32_t k = 0; k < t.mesh.triangles.size(); k += 7) {
    const FacePoint p = to_face_point(part, t, k, Vec3(0.2, 0.3, 0.5));
    const Tri& tri = t.mesh.triangles[k];
    const Vec3 x = 0.2 * t.mesh.positions[tri[0]] + 0.3 * t.mesh.positions[tri[1]] +
                   0.5 * t.mesh.positions[tri[2]];
    worst_exact = std::max(worst_exact, std::abs(p.point.norm() - 10.0));
    worst_mesh = std::max(worst_mesh, (p.point - x).norm());
  }
  EXPECT_LT(worst_exact, 1e-9);                      // on the sphere
  EXPECT_LE(worst_mesh, 2.0 * t.linear_deflection);  // and near the triangle it came from
  EXPECT_GT(worst_mesh, 0.0);
}

TEST(BrepTessellation, BadOptionsAreRefused) {
  const BrepPart part = make_part(BRepPrimAPI_MakeSphere(1.0).Shape());
  for (double bad : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    TessellationOptions o;
    o.linear_deflection = bad;
    EXPECT_THROW(tessellate(part, o), InvalidInputError) << bad;
    TessellationOptions a;
    a.angular_deflection = bad;
    EXPECT_THROW(tessellate(part, a), InvalidInputError) << bad;
  }
  EXPECT_THROW(tessellate(BrepPart{}), InvalidInputError);
  const TessellatedPart t = tessellate(part);
  EXPECT_THROW(to_face_point(part, t, static_cast<std::uint32_t>(t.face_of.size()), Vec3(1, 0, 0)),
               InvalidInputError);
}

}  // namespace
}  // namespace shotpaint
