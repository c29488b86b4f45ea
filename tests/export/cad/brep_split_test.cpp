#include "shotpaint/export/cad/brep_split.h"

#include <gtest/gtest.h>

#include <BRepAdaptor_Curve.hxx>
#include <BRepAlgoAPI_Common.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <algorithm>
#include <cmath>
#include <string>

#include "body_checks.h"
#include "export/export_test_support.h"
#include "occt_part.h"
#include "shotpaint/export/cad/split_painted_part.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/painted_mesh.h"
#include "shotpaint/samples/toothbrush.h"

namespace shotpaint {
namespace {

// A part (the toothbrush unless given) painted with one stroke, and its
// smooth boundaries.
struct PaintedBrush {
  BrepPart part = make_toothbrush_part();
  TessellatedPart mesh;
  LeafMesh leaves;
  std::vector<SmoothBoundary> curves;
  double painted_area = 0.0;
};

// Paints one stroke on `b.part` (tessellated with `deflection`, 0 = the
// default), each sample the surface point nearest one of `near`, then
// traces and smooths the boundaries.
void paint_stroke_near(PaintedBrush& b, const std::vector<Vec3>& near, double radius,
                       Material material, double deflection = 0.0) {
  TessellationOptions tessellation;
  tessellation.linear_deflection = deflection;
  b.mesh = tessellate(b.part, tessellation);
  PaintedMesh painted(b.mesh.mesh);
  Stroke stroke{0, {}};
  for (const Vec3& x : near) {
    StrokeSample s;
    s.position = painted.surface().closest_point(x).point;
    s.radius = radius;
    s.material = material;
    stroke.samples.push_back(s);
  }
  painted.paint_stroke(stroke);
  b.leaves = extract_leaf_mesh(painted.forest());
  b.curves = smooth_boundaries(b.leaves, painted.surface());
  b.painted_area = test::painted_area(b.leaves, material);
}

// The thumb pad on top of the toothbrush's grip: a short stroke along x.
PaintedBrush paint_brush(double radius, Material material = 1) {
  PaintedBrush b;
  const double x0 = toothbrush_grip_x();
  std::vector<Vec3> above;
  for (int k = 0; k <= 10; ++k) above.emplace_back(x0 - 10.0 + 2.0 * k, 0.0, 30.0);
  paint_stroke_near(b, above, radius, material);
  return b;
}

void expect_sound(const BrepSplitResult& r, double part_volume) {
  for (const BodyReport& body : r.report.bodies) {
    std::printf("  body %s: volume %.4f valid %d closed %d\n", body.name.c_str(), body.volume,
                body.valid, body.closed);
  }
  std::printf("  part %.4f, sum error %.3g, overlap %.3g\n", part_volume, r.report.volume_sum_error,
              r.report.overlap_volume);
  for (const BodyReport& body : r.report.bodies) {
    EXPECT_TRUE(body.valid) << body.name;
    EXPECT_TRUE(body.closed) << body.name;
    EXPECT_GT(body.volume, 0.0) << body.name;
  }
  EXPECT_LE(r.report.volume_sum_error, 1e-6);
  EXPECT_LE(r.report.overlap_volume, 1e-6 * part_volume);
  // The report integrates the part accurately; part.volume() is OCCT's quick
  // rule (2e-6 off on the real screw): this only checks it is the same part.
  EXPECT_NEAR(r.report.input_volume, part_volume, 1e-4 * part_volume);
}

// A skin split of `b` with thickness t, checked like every split, and its
// one skin's thickness checked to 1% (the issue's target).
BrepSplitResult split_one_skin(const PaintedBrush& b, double t) {
  MaterialTable materials;
  SplitOptions options;
  options.thickness = t;
  BrepSplitResult r = split_part(b.part, b.mesh, b.leaves, b.curves, materials, options);
  EXPECT_EQ(r.report.bodies.size(), 2u);
  expect_sound(r, b.part.volume());
  EXPECT_EQ(r.skin_thickness.size(), 1u);
  if (!r.skin_thickness.empty()) {
    std::printf("  skin thickness %.6f median over %zu rays\n", r.skin_thickness[0].median,
                r.skin_thickness[0].samples);
    EXPECT_GT(r.skin_thickness[0].samples, 20u);
    EXPECT_NEAR(r.skin_thickness[0].median, t, 0.01 * t);
  }
  return r;
}

TEST(BrepSplit, SkinUnderAThumbPadOnTheToothbrush) {
  const PaintedBrush b = paint_brush(4.0);
  ASSERT_EQ(b.curves.size(), 1u);
  MaterialTable materials;
  SplitOptions options;
  options.thickness = 1.0;
  std::vector<std::string> steps;
  options.on_step = [&](const std::string& s) { steps.push_back(s); };
  const BrepSplitResult r = split_part(b.part, b.mesh, b.leaves, b.curves, materials, options);
  ASSERT_EQ(r.report.bodies.size(), 2u);
  EXPECT_EQ(r.report.bodies[0].name, "substrate");
  EXPECT_EQ(r.report.bodies[0].material_id, 0);
  EXPECT_EQ(r.report.bodies[1].material_id, 1);
  expect_sound(r, b.part.volume());
  // A skin 1 mm thick under the pad: its volume is the pad's area times the
  // thickness, less on a convex surface (inner side shorter by ~t/r, r >= 7).
  const double skin = r.report.bodies[1].volume;
  std::printf("  pad area %.2f mm2, skin volume %.2f mm3 (area x t = %.2f)\n", b.painted_area, skin,
              b.painted_area * options.thickness);
  EXPECT_LT(skin, 1.02 * b.painted_area * options.thickness);
  EXPECT_GT(skin, 0.8 * b.painted_area * options.thickness);
  EXPECT_GE(steps.size(), 4u);
  // The issue's check: the skin is t thick (1%) wherever the geometry allows.
  ASSERT_EQ(r.skin_thickness.size(), 1u);
  const SkinThickness& t = r.skin_thickness[0];
  std::printf("  thickness over %zu rays: min %.5f median %.5f max %.5f\n", t.samples, t.min,
              t.median, t.max);
  EXPECT_GT(t.samples, 20u);
  EXPECT_NEAR(t.median, options.thickness, 0.01 * options.thickness);
  EXPECT_NEAR(t.min, options.thickness, 0.01 * options.thickness);
  EXPECT_NEAR(t.max, options.thickness, 0.01 * options.thickness);
}

// A band painted round the grip: a ring of samples round the handle's
// cross-section, each one painting what faces it. Its two boundary loops
// cross the side face's seam (the loft's sections start on +y).
PaintedBrush paint_ring(double radius, double deflection = 0.0) {
  PaintedBrush b;
  std::vector<Vec3> near;
  for (int k = 0; k <= 72; ++k) {
    const double a = 2.0 * M_PI * k / 72.0;
    near.emplace_back(55.0, 9.0 * std::cos(a), 1.6 + 6.6 * std::sin(a));
  }
  paint_stroke_near(b, near, radius, 1, deflection);
  return b;
}

// The split divides closed faces in two first, so the loops cross ordinary
// edges. Before that, with the loops cut at the seam itself, this split
// succeeded at one of these deflections and failed at the others; so every
// one is tried.
TEST(BrepSplit, SkinUnderABandRoundTheGripAtSeveralMeshings) {
  for (double deflection : {0.0, 0.2, 0.25}) {
    SCOPED_TRACE("deflection " + std::to_string(deflection));
    const PaintedBrush b = paint_ring(4.0, deflection);
    ASSERT_EQ(b.curves.size(), 2u);  // the band's two edges, each a loop round the handle
    const BrepSplitResult r = split_one_skin(b, 1.0);
    ASSERT_EQ(r.report.bodies.size(), 2u);
    // On a convex handle the band's inner side is shorter: a little under area x t.
    const double skin = r.report.bodies[1].volume;
    EXPECT_LT(skin, 1.0 * b.painted_area);
    EXPECT_GT(skin, 0.8 * b.painted_area);
  }
}

// Real STEP parts that Debian ships (occt-misc), painted as the benchmarks
// paint them (bench/split_cases.cpp): a pad on the screw's shank, a closed
// cylinder whose faces a STEP assembly places with a location, and a pad on
// a B-spline face of the link rod's web.
PaintedBrush paint_real(const std::string& file, const Vec3& from, const Vec3& to, int samples,
                        double radius) {
  PaintedBrush b;
  b.part = read_brep_part(std::string("/usr/share/opencascade/data/step/") + file);
  std::vector<Vec3> near;
  for (int k = 0; k < samples; ++k) near.push_back(from + (to - from) * k / (samples - 1.0));
  paint_stroke_near(b, near, radius, 1);
  return b;
}

TEST(BrepSplit, SkinOnRealStepParts) {
  struct Case {
    const char* file;
    Vec3 from, to;
    int samples;
    double radius, thickness;
  };
  for (const Case& c :
       {Case{"screw.step", {-27.9, -0.83, -20.0}, {-27.9, -0.83, -13.0}, 8, 2.5, 1.0},
        Case{"linkrods.step", {5.55, 2.3, 0.97}, {6.05, 2.3, 0.97}, 6, 0.2, 0.1}}) {
    SCOPED_TRACE(c.file);
    const PaintedBrush b = paint_real(c.file, c.from, c.to, c.samples, c.radius);
    ASSERT_EQ(b.curves.size(), 1u);
    const BrepSplitResult r = split_one_skin(b, c.thickness);
    ASSERT_EQ(r.report.bodies.size(), 2u);
    const double skin = r.report.bodies[1].volume;
    EXPECT_GT(skin, 0.7 * b.painted_area * c.thickness);
    EXPECT_LT(skin, 1.3 * b.painted_area * c.thickness);
  }
}

TEST(BrepSplit, SkinUnderAWholeFaceOfABox) {
  // A face filled right up to its edges, as a designer paints a CAD face:
  // the boundary runs along the part's own edges, and the skin is a slab.
  PaintedBrush b;
  b.part = make_part(BRepPrimAPI_MakeBox(40.0, 20.0, 10.0).Shape());
  b.mesh = tessellate(b.part);
  b.leaves = extract_leaf_mesh(PaintedMesh(b.mesh.mesh).forest());
  const auto& x = b.leaves.mesh.positions;
  for (std::size_t t = 0; t < b.leaves.mesh.triangles.size(); ++t) {
    const Tri& q = b.leaves.mesh.triangles[t];
    if ((x[q[1]] - x[q[0]]).cross(x[q[2]] - x[q[0]]).normalized().z() > 0.99)
      b.leaves.materials[t] = 1;
  }
  b.curves = smooth_boundaries(b.leaves, TriangleBvh(b.leaves.mesh));
  ASSERT_EQ(b.curves.size(), 1u);
  for (const Vec3& p : b.curves[0].points) EXPECT_NEAR(p.z(), 10.0, 1e-9) << p.transpose();
  const BrepSplitResult r = split_one_skin(b, 1.5);
  ASSERT_EQ(r.report.bodies.size(), 2u);
  EXPECT_NEAR(r.report.bodies[1].volume, 40.0 * 20.0 * 1.5, 1e-6);
}

TEST(BrepSplit, ABandCannotBeSweptThrough) {
  const PaintedBrush b = paint_ring(4.0);
  MaterialTable materials;
  SplitOptions options;
  options.mode = SplitMode::kCut;
  options.surface = CutSurface::kSweep;
  // No direction: the band's normals cancel out.
  EXPECT_NE(test::message_of([&] {
              split_part(b.part, b.mesh, b.leaves, b.curves, materials, options);
            }).find("wraps round the part"),
            std::string::npos);
  // Along the handle's axis the cut would slide along the surface.
  options.direction = Vec3::UnitX();
  EXPECT_NE(test::message_of([&] {
              split_part(b.part, b.mesh, b.leaves, b.curves, materials, options);
            }).find("would run along the part's surface"),
            std::string::npos);
}

// The band's slice of the handle: between the surfaces spanning its two
// loops, three bodies in all. The same whether asked for or chosen because
// no sweep will do.
TEST(BrepSplit, ABandIsCutThroughBySurfacesSpanningItsLoops) {
  const PaintedBrush b = paint_ring(4.0);
  ASSERT_EQ(b.curves.size(), 2u);
  MaterialTable materials;
  std::vector<double> slice;
  for (CutSurface surface : {CutSurface::kSpan, CutSurface::kAuto}) {
    SCOPED_TRACE(cut_surface_name(surface));
    SplitOptions options;
    options.mode = SplitMode::kCut;
    options.surface = surface;
    std::vector<std::string> steps;
    options.on_step = [&](const std::string& s) { steps.push_back(s); };
    BrepSplitResult r;
    ASSERT_NO_THROW(r = split_part(b.part, b.mesh, b.leaves, b.curves, materials, options));
    expect_sound(r, b.part.volume());
    ASSERT_EQ(r.report.bodies.size(), 3u);
    EXPECT_EQ(r.report.bodies[2].name, "Paint 1 (cut)");
    slice.push_back(r.report.bodies[2].volume);
    // The slice is the handle between the loops: about the band's width
    // (twice the brush radius, 8) times the section (9 x 6.6 ellipse).
    EXPECT_GT(slice.back(), 0.5 * 8.0 * M_PI * 9.0 * 6.6);
    EXPECT_LT(slice.back(), 2.0 * 8.0 * M_PI * 9.0 * 6.6);
    const bool said = std::any_of(steps.begin(), steps.end(), [](const std::string& s) {
      return s.find("spanning each region's border instead") != std::string::npos;
    });
    EXPECT_EQ(said, surface == CutSurface::kAuto);
  }
  EXPECT_NEAR(slice[0], slice[1], 1e-9 * slice[0]);
}

TEST(BrepSplit, CutThroughAlongTheVertical) {
  const PaintedBrush b = paint_brush(4.0);
  ASSERT_EQ(b.curves.size(), 1u);
  MaterialTable materials;
  SplitOptions options;
  options.mode = SplitMode::kCut;
  options.direction = Vec3::UnitZ();
  const BrepSplitResult r = split_part(b.part, b.mesh, b.leaves, b.curves, materials, options);
  ASSERT_GE(r.report.bodies.size(), 2u);
  expect_sound(r, b.part.volume());
  bool cut = false;
  for (const BodyReport& body : r.report.bodies) cut = cut || body.material_id == 1;
  EXPECT_TRUE(cut);
}

TEST(BrepSplit, BadInputIsRefusedBeforeAnyWork) {
  const PaintedBrush b = paint_brush(4.0);
  MaterialTable materials;
  for (double bad : {0.0, -1.0, std::nan(""), 1000.0}) {
    SplitOptions o;
    o.thickness = bad;
    EXPECT_THROW(split_part(b.part, b.mesh, b.leaves, b.curves, materials, o), InvalidInputError)
        << bad;
  }
  LeafMesh nothing = b.leaves;
  std::fill(nothing.materials.begin(), nothing.materials.end(), Material{0});
  EXPECT_THROW(split_part(b.part, b.mesh, nothing, b.curves, materials, {}), InvalidInputError);
  LeafMesh everything = b.leaves;
  std::fill(everything.materials.begin(), everything.materials.end(), Material{2});
  EXPECT_THROW(split_part(b.part, b.mesh, everything, b.curves, materials, {}), InvalidInputError);
}

// One dab of material 1, radius r, at the surface point nearest `near`.
void dab_near(PaintedMesh& painting, const Vec3& near, double r) {
  StrokeSample dab;
  dab.position = painting.surface().closest_point(near).point;
  dab.radius = r;
  dab.material = 1;
  painting.paint_stroke({0, {dab}});
}

// The most ordinary overmold part: a cylinder R 10, 80 long, with 2 mm
// fillets on both circular edges. One dab at the centre of its top end.
BrepPart filleted_cylinder() {
  const TopoDS_Shape cylinder = BRepPrimAPI_MakeCylinder(10.0, 80.0).Shape();
  BRepFilletAPI_MakeFillet round(cylinder);
  for (TopExp_Explorer e(cylinder, TopAbs_EDGE); e.More(); e.Next()) {
    BRepAdaptor_Curve c(TopoDS::Edge(e.Current()));
    if (c.GetType() == GeomAbs_Circle) round.Add(2.0, TopoDS::Edge(e.Current()));
  }
  return make_part(round.Shape());
}

class FilletedEndDab : public ::testing::TestWithParam<double> {};

TEST_P(FilletedEndDab, SplitsInSkinModeAtEveryThickness) {
  // Radius 8 puts the boundary on the junction of the flat end and the
  // fillet (tangent faces): the curve zigzagged across that edge and left
  // slivers ("the Boolean that cuts out the skins failed", "the Paint 1 skin
  // came out empty"). It now runs along the edge, so the skin is the flat
  // end's disc, t thick. Painted and split as every caller does it.
  const double radius = GetParam();
  const BrepPart part = filleted_cylinder();
  const TessellatedPart mesh = tessellate(part);
  for (double t : {0.5, 1.5}) {
    SCOPED_TRACE("R " + std::to_string(radius) + ", t " + std::to_string(t));
    PaintedMesh painting(mesh.mesh);
    dab_near(painting, Vec3(0.0, 0.0, 85.0), radius);
    SplitOptions options;
    options.thickness = t;
    PaintedPartSplit r;
    ASSERT_NO_THROW(r = split_painted_part(part, mesh, painting, MaterialTable{}, options));
    ASSERT_EQ(r.split.report.bodies.size(), 2u);
    expect_sound(r.split, part.volume());
    if (radius == 8.0) {
      EXPECT_NEAR(r.split.report.bodies[1].volume, M_PI * 64.0 * t, 1e-6 * M_PI * 64.0 * t);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Radii, FilletedEndDab, ::testing::Values(6.0, 8.0, 10.0, 12.0, 14.0, 18.0),
                         [](const auto& p) { return "R" + std::to_string(int(p.param)); });

TEST(BrepSplit, SkinOverASharpRim) {
  // A dab on the rim of a plain cylinder's flat end: the patch is part end
  // and part side, meeting at a right angle. The simple offset of the two
  // crossed itself there (BRepCheck passed it) and the skin came out empty.
  const BrepPart part = make_part(BRepPrimAPI_MakeCylinder(12.0, 30.0).Shape());
  const TessellatedPart mesh = tessellate(part);
  for (double t : {0.5, 1.0}) {
    SCOPED_TRACE("t " + std::to_string(t));
    PaintedMesh painting(mesh.mesh);
    dab_near(painting, Vec3(-12.0, 0.3, 0.0), 2.6);
    SplitOptions options;
    options.thickness = t;
    PaintedPartSplit r;
    ASSERT_NO_THROW(r = split_painted_part(part, mesh, painting, MaterialTable{}, options));
    expect_sound(r.split, part.volume());
    ASSERT_EQ(r.split.report.bodies.size(), 2u);
    expect_sound(r.split, part.volume());
    ASSERT_EQ(r.split.skin_thickness.size(), 1u);
    EXPECT_NEAR(r.split.skin_thickness[0].median, t, 0.01 * t);
  }
}

// The painted end of the filleted cylinder cut off: the sweep along the
// end's normal would slide down the side, so the cut is made by the plane
// across the border (chosen automatically, and the same when asked for).
// The cap is the part above that plane: measured here by a Boolean with a
// box above the border's mean height.
class CutOffEnd : public ::testing::TestWithParam<double> {};

TEST_P(CutOffEnd, ByTheSurfaceSpanningItsBorder) {
  const double radius = GetParam();
  const BrepPart part = filleted_cylinder();
  const TessellatedPart mesh = tessellate(part);
  PaintedMesh painting(mesh.mesh);
  dab_near(painting, Vec3(0.0, 0.0, 85.0), radius);
  for (CutSurface surface : {CutSurface::kAuto, CutSurface::kSpan}) {
    SCOPED_TRACE(cut_surface_name(surface));
    SplitOptions options;
    options.mode = SplitMode::kCut;
    options.surface = surface;
    PaintedPartSplit r;
    ASSERT_NO_THROW(r = split_painted_part(part, mesh, painting, MaterialTable{}, options));
    expect_sound(r.split, part.volume());
    ASSERT_EQ(r.split.report.bodies.size(), 2u);
    EXPECT_EQ(r.split.report.bodies[1].name, "Paint 1 (cut)");
    ASSERT_EQ(r.boundaries.curves.size(), 1u);
    double z = 0.0;
    for (const Vec3& x : r.boundaries.curves[0].points) z += x.z();
    z /= double(r.boundaries.curves[0].points.size());
    BRepAlgoAPI_Common above(part.impl().shape,
                             BRepPrimAPI_MakeBox(gp_Pnt(-20, -20, z), gp_Pnt(20, 20, 90)).Shape());
    ASSERT_FALSE(above.HasErrors());
    const double cap = volume_of(above.Shape());
    std::printf("  R %.0f: border at z %.3f, cap %.3f, part above it %.3f\n", radius, z,
                r.split.report.bodies[1].volume, cap);
    EXPECT_NEAR(r.split.report.bodies[1].volume, cap, 0.01 * cap);
  }
}

INSTANTIATE_TEST_SUITE_P(Radii, CutOffEnd, ::testing::Values(12.0, 14.0, 18.0),
                         [](const auto& p) { return "R" + std::to_string(int(p.param)); });

// A dab on the side of the filleted cylinder: its border is a saddle-shaped
// loop, spanned by the quadratic patch fitted to it, which cuts a lens off
// the side.
TEST(BrepSplit, ADabOnACurvedSideIsCutOffByAPatchAcrossItsBorder) {
  const BrepPart part = filleted_cylinder();
  const TessellatedPart mesh = tessellate(part);
  PaintedMesh painting(mesh.mesh);
  dab_near(painting, Vec3(12.0, 0.0, 40.0), 7.0);
  SplitOptions options;
  options.mode = SplitMode::kCut;
  options.surface = CutSurface::kSpan;
  PaintedPartSplit r;
  ASSERT_NO_THROW(r = split_painted_part(part, mesh, painting, MaterialTable{}, options));
  expect_sound(r.split, part.volume());
  ASSERT_EQ(r.split.report.bodies.size(), 2u);
  // The lens lies inside the dab's sphere, beyond the loop's nearest point
  // to the axis.
  const double lens = r.split.report.bodies[1].volume;
  double nearest = 10.0;
  for (const Vec3& x : r.boundaries.curves.at(0).points) nearest = std::min(nearest, x.x());
  std::printf("  lens %.3f, loop comes to x = %.3f\n", lens, nearest);
  EXPECT_GT(lens, 0.0);
  EXPECT_LT(lens, 4.0 / 3.0 * M_PI * 7.0 * 7.0 * 7.0);
  BRepAlgoAPI_Common beyond(part.impl().shape,
                            BRepPrimAPI_MakeBox(gp_Pnt(nearest, -20, 0), gp_Pnt(20, 20, 90)).Shape());
  ASSERT_FALSE(beyond.HasErrors());
  EXPECT_LT(lens, volume_of(beyond.Shape()));
}

}  // namespace
}  // namespace shotpaint
