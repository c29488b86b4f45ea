#include "shotpaint/geometry/paint/sphere_paint.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/paint_test_meshes.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint {
namespace {

using test::sample_at;

Stroke dab(const Vec3& p, double r, Material m) { return Stroke{0, {sample_at(p, r, m)}}; }

double area_where(const PaintedMesh& mesh, Material m, const std::function<bool(NodeId)>& where) {
  double area = 0.0;
  const SubdivisionForest& f = mesh.forest();
  for (NodeId root = 0; root < f.base_triangle_count(); ++root) {
    f.for_each_leaf(root, [&](NodeId leaf) {
      if (f.node(leaf).material == m && where(leaf)) area += f.area(leaf);
    });
  }
  return area;
}

// Paper Fig. 7a: the far side of a thin plate is inside the sphere but faces
// away from the force.
TEST(SpherePaint, ForceRuleKeepsTheFarSideOfAThinPlateClean) {
  const double r = 1.0;
  PaintedMesh plate(test::box(Vec3(-5, -5, -0.1), Vec3(5, 5, 0.1)));
  plate.paint_stroke(dab(Vec3(0, 0, 0.1), r, 1));
  const SubdivisionForest& f = plate.forest();
  const double top = area_where(plate, 1, [&](NodeId l) { return f.normal(l).z() > 0.5; });
  const double bottom = area_where(plate, 1, [&](NodeId l) { return f.normal(l).z() < -0.5; });
  EXPECT_GT(top, 0.8 * M_PI * r * r * 0.81);
  EXPECT_EQ(bottom, 0.0);
}

// The sides of a post below a dab centred on its top (as on every CAD part's
// end) are at a right angle to the force, F.n = 0: they are painted where
// the sphere holds them, not left to the sign of a rounding error. Faces
// turned away (the bottom) still are not.
TEST(SpherePaint, FacesAtARightAngleToTheForceArePaintedInsideTheSphere) {
  const double r = 3.0;
  PaintedMesh post(test::box(Vec3(-2, -2, -5), Vec3(2, 2, 5)));
  post.paint_stroke(dab(Vec3(0, 0, 5), r, 1));
  const SubdivisionForest& f = post.forest();
  const double sides = area_where(post, 1, [&](NodeId l) { return std::abs(f.normal(l).z()) < 0.01; });
  const double bottom = area_where(post, 1, [&](NodeId l) { return f.normal(l).z() < -0.5; });
  // Each side inside the sphere: a half disc of radius sqrt(r^2 - 2^2) = rho
  // cut to |x| <= 2, of area 2 (sqrt(rho^2 - 4) + rho^2 / 2 asin(2 / rho)).
  const double rho2 = r * r - 4.0, rho = std::sqrt(rho2);
  const double each = 2.0 * (std::sqrt(rho2 - 4.0) + 0.5 * rho2 * std::asin(2.0 / rho));
  EXPECT_GT(sides, 0.7 * 4.0 * each);
  EXPECT_LT(sides, 4.0 * each);
  EXPECT_EQ(bottom, 0.0);
}

// The force at a contact on a CAD part's flat end (a fan of slivers whose
// corners all lie on the sharp rim) is the end's own normal, not a blend of
// the rim's leaning vertex normals: a dab over the end paints the side all
// round alike. Before, the blended force leant by tens of degrees and one
// side of the cylinder stayed bare.
TEST(SpherePaint, ADabOverAFannedEndPaintsTheSideAllRound) {
  const double r = 10.0, h = 60.0, R = 14.0;
  PaintedMesh cylinder(test::cad_like_cylinder(39, r, h));
  cylinder.paint_stroke(dab(Vec3(0.3, -0.2, h), R, 1));
  const SubdivisionForest& f = cylinder.forest();
  std::vector<double> sector(8, 0.0);
  for (int k = 0; k < 8; ++k) {
    sector[k] = area_where(cylinder, 1, [&](NodeId l) {
      const Vec3 c = (f.corners(l)[0] + f.corners(l)[1] + f.corners(l)[2]) / 3.0;
      const double a = std::atan2(c.y(), c.x()) + M_PI;
      return std::abs(f.normal(l).z()) < 0.1 && int(a / (M_PI / 4.0)) % 8 == k;
    });
  }
  // Each sector of the side within the sphere: an eighth of the band from
  // h - sqrt(R^2 - r^2) up, about 2 pi r / 8 x 9.8 = 77.
  const double band = 2.0 * M_PI * r / 8.0 * std::sqrt(R * R - r * r);
  for (int k = 0; k < 8; ++k) {
    SCOPED_TRACE("sector " + std::to_string(k));
    EXPECT_GT(sector[k], 0.75 * band);
    EXPECT_LT(sector[k], 1.02 * band);
  }
}

// Paper Fig. 7b: a second sheet within the sphere but not connected to the
// contact is not painted, even though it faces the same way.
TEST(SpherePaint, ConnectivityRuleDoesNotJumpAGap) {
  TriangleMesh sheets = test::flat_grid(4, 4.0);
  TriangleMesh second = test::flat_grid(4, 4.0);
  const auto offset = static_cast<std::uint32_t>(sheets.positions.size());
  for (Vec3 p : second.positions) sheets.positions.push_back(p + Vec3(4.3, 0, 0));  // gap 0.3
  for (Tri t : second.triangles)
    sheets.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  PaintedMesh mesh(sheets);
  const double r = 1.0;
  mesh.paint_stroke(dab(Vec3(3.9, 2.0, 0.0), r, 3));
  const SubdivisionForest& f = mesh.forest();
  auto on_second = [&](NodeId l) { return f.corners(l)[0].x() > 4.15; };
  auto on_first = [&](NodeId l) { return f.corners(l)[0].x() < 4.15; };
  EXPECT_GT(area_where(mesh, 3, on_first), 0.5);
  EXPECT_EQ(area_where(mesh, 3, on_second), 0.0);
}

// A dab on a flat, finely refined surface paints the leaves whose corners are
// all within R. Every leaf is shorter than d' = R/10, so any leaf touching the
// disc of radius R - d' lies within R: the painted area is between
// pi (R - d')^2 and pi R^2.
TEST(SpherePaint, DabAreaOnAFlatGridIsCloseToPiRSquared) {
  for (double r : {0.5, 1.0, 2.0}) {
    PaintedMesh mesh(test::flat_grid(10, 10.0));
    mesh.paint_stroke(dab(Vec3(5.05, 4.93, 0), r, 1));
    const double area = mesh.material_areas()[1];
    const double d = 0.1 * r;
    EXPECT_LE(area, M_PI * r * r) << r;
    EXPECT_GE(area, M_PI * (r - d) * (r - d)) << r;
  }
}

TEST(SpherePaint, SweptCapsuleLeavesNoGapsBetweenDistantSamples) {
  PaintedMesh mesh(test::flat_grid(10, 10.0));
  const double r = 0.5;
  // Two samples 6 R apart in one stroke: the capsule between them is painted.
  Stroke stroke{0, {sample_at(Vec3(2, 5, 0), r, 1), sample_at(Vec3(5, 5, 0), r, 1)}};
  mesh.paint_stroke(stroke);
  const SubdivisionForest& f = mesh.forest();
  for (double x = 2.0; x <= 5.0; x += 0.25) {
    // Grid cell (i, j) holds base triangles 2 (10 j + i) and 2 (10 j + i) + 1.
    const Vec3 p(x + 0.013, 5.2, 0.0);
    const int cell = 10 * 5 + static_cast<int>(p.x());
    const bool lower = p.x() - std::floor(p.x()) > p.y() - 5.0;
    const NodeId root = static_cast<NodeId>(2 * cell + (lower ? 0 : 1));
    EXPECT_EQ(f.node(f.locate_leaf(root, p)).material, 1) << "gap at x = " << x;
  }
  // The painted area is that of the capsule, not two discs.
  const double area = mesh.material_areas()[1];
  const double capsule = M_PI * r * r + 2 * r * 3.0;
  EXPECT_GT(area, 0.85 * capsule);
  EXPECT_LE(area, capsule + 1e-9);
}

TEST(SpherePaint, PaintingWithBaseMaterialErases) {
  PaintedMesh mesh(test::flat_grid(6, 6.0));
  mesh.paint_stroke(dab(Vec3(3, 3, 0), 1.0, 2));
  const double painted = mesh.material_areas()[2];
  ASSERT_GT(painted, 2.0);
  mesh.paint_stroke(dab(Vec3(3, 3, 0), 1.5, 0));
  EXPECT_EQ(mesh.material_areas()[2], 0.0);
  EXPECT_NEAR(mesh.material_areas()[0], 36.0, 1e-9);
  // Merge-back returned the grid to its original triangles.
  EXPECT_EQ(mesh.forest().leaf_count(), 72u);
}

TEST(SpherePaint, SampleOutOfContactPaintsNothing) {
  PaintedMesh mesh(test::flat_grid(6, 6.0));
  const SampleResult r = mesh.paint_stroke(dab(Vec3(3, 3, 2.0), 1.0, 2));
  EXPECT_FALSE(r.contact);
  EXPECT_EQ(mesh.material_areas()[2], 0.0);
  EXPECT_EQ(mesh.forest().leaf_count(), 72u);
}

}  // namespace
}  // namespace shotpaint
