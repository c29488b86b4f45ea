#include "body_checks.h"

#include <gtest/gtest.h>

#include <BRepAlgoAPI_Common.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepOffsetAPI_ThruSections.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeHalfSpace.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <GeomConvert.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_Circle.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Wire.hxx>
#include <cmath>
#include <gp_Ax1.hxx>
#include <gp_Ax2.hxx>
#include <gp_Trsf.hxx>
#include <gp_Vec.hxx>
#include <math.hxx>
#include <math_Vector.hxx>
#include <vector>

#include "occt_part.h"
#include "shotpaint/samples/toothbrush.h"

namespace shotpaint {
namespace {

double relative(double value, double exact) { return std::abs(value - exact) / std::abs(exact); }

// A circle as a rational B-spline with `extra` more knots: the same circle,
// but a curve of many spans, as the split's curves are.
TopoDS_Wire spline_circle(double z, double radius, int extra) {
  const Handle(Geom_Circle) circle = new Geom_Circle(gp_Ax2(gp_Pnt(0.0, 0.0, z), gp::DZ()), radius);
  const Handle(Geom_BSplineCurve) curve = GeomConvert::CurveToBSplineCurve(circle);
  const double a = curve->FirstParameter(), b = curve->LastParameter();
  for (int i = 1; i < extra; ++i) curve->InsertKnot(a + (b - a) * (i + 0.37) / extra);
  return BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(curve));
}

// A cone frustum lofted through two such circles: a B-spline side face.
TopoDS_Shape spline_frustum(double r0, double r1, double height, int extra) {
  BRepOffsetAPI_ThruSections loft(/*isSolid=*/true, /*ruled=*/false);
  loft.AddWire(spline_circle(0.0, r0, extra));
  loft.AddWire(spline_circle(height, r1, extra));
  loft.Build();
  return loft.Shape();
}

// z = height(x, y) over [-2, 12]^2: a bicubic Bezier surface (x, y linear in
// u, v, so z is a bicubic polynomial of x and y), refined to 12 x 12 spans.
struct BumpySheet {
  Handle(Geom_BSplineSurface) surface;
  // The exact volume under it over [0, 10]^2: the integrand is a bicubic
  // polynomial, so 4 x 4 Gauss-Legendre points integrate it exactly.
  double volume_under_square() const {
    math_Vector t(1, 4), w(1, 4);
    math::GaussPoints(4, t);
    math::GaussWeights(4, w);
    double sum = 0.0;
    for (int i = 1; i <= 4; ++i) {
      for (int j = 1; j <= 4; ++j) {
        const double x = 5.0 + 5.0 * t(i), y = 5.0 + 5.0 * t(j);
        const gp_Pnt p = surface->Value((x + 2.0) / 14.0, (y + 2.0) / 14.0);
        sum += 25.0 * w(i) * w(j) * p.Z();
      }
    }
    return sum;
  }
};

BumpySheet bumpy_sheet() {
  const double z[4][4] = {{4, 6, 5, 3}, {7, 2, 8, 5}, {3, 9, 1, 6}, {5, 4, 7, 4}};
  TColgp_Array2OfPnt poles(1, 4, 1, 4);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j)
      poles(i + 1, j + 1) = gp_Pnt(-2.0 + 14.0 * i / 3.0, -2.0 + 14.0 * j / 3.0, z[i][j]);
  }
  TColStd_Array1OfReal knots(1, 2);
  knots(1) = 0.0;
  knots(2) = 1.0;
  TColStd_Array1OfInteger mults(1, 2);
  mults.Init(4);
  BumpySheet sheet;
  sheet.surface = new Geom_BSplineSurface(poles, knots, knots, mults, mults, 3, 3);
  for (int k = 1; k < 12; ++k) {
    sheet.surface->InsertUKnot((k + 0.21) / 12.0, 1, 1e-9);
    sheet.surface->InsertVKnot((k + 0.43) / 12.0, 1, 1e-9);
  }
  return sheet;
}

TEST(BodyChecks, AccurateVolumeOfAnalyticSolids) {
  EXPECT_LT(relative(accurate_volume(BRepPrimAPI_MakeBox(2.0, 3.0, 4.0).Shape()), 24.0), 1e-12);
  const TopoDS_Shape cylinder = BRepPrimAPI_MakeCylinder(3.0, 5.0).Shape();
  EXPECT_LT(relative(accurate_volume(cylinder), M_PI * 9.0 * 5.0), 1e-12);
  const TopoDS_Shape sphere = BRepPrimAPI_MakeSphere(gp_Pnt(40.0, -7.0, 3.0), 2.0).Shape();
  EXPECT_LT(relative(accurate_volume(sphere), 4.0 / 3.0 * M_PI * 8.0), 1e-12);
  const TopoDS_Shape torus = BRepPrimAPI_MakeTorus(5.0, 1.5).Shape();
  EXPECT_LT(relative(accurate_volume(torus), 2.0 * M_PI * M_PI * 5.0 * 1.5 * 1.5), 1e-12);
}

TEST(BodyChecks, AccurateVolumeOfAHoledBox) {
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(10.0, 10.0, 10.0).Shape();
  const TopoDS_Shape drill =
      BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(4.0, 5.0, -1.0), gp::DZ()), 2.0, 12.0).Shape();
  const TopoDS_Shape holed = BRepAlgoAPI_Cut(box, drill).Shape();
  EXPECT_LT(relative(accurate_volume(holed), 1000.0 - M_PI * 4.0 * 10.0), 1e-12);
}

TEST(BodyChecks, AccurateVolumeOfASplineLoftWherePlainGaussFails) {
  const double exact = M_PI * 20.0 * (100.0 + 60.0 + 36.0) / 3.0;
  for (int extra : {1, 40}) {
    const TopoDS_Shape frustum = spline_frustum(10.0, 6.0, 20.0, extra);
    EXPECT_LT(relative(accurate_volume(frustum), exact), 1e-9) << extra << " extra knots";
    EXPECT_GT(relative(volume_of(frustum), exact), 1e-3) << extra << " extra knots";
  }
}

TEST(BodyChecks, AccurateVolumeOfASplinePrismCutByABall) {
  // The cut-through mode's bodies: faces on sweeps of many-knot curves.
  const TopoDS_Face base = BRepBuilderAPI_MakeFace(spline_circle(0.0, 10.0, 40));
  const TopoDS_Shape prism = BRepPrimAPI_MakePrism(base, gp_Vec(0.0, 0.0, 20.0)).Shape();
  const TopoDS_Shape ball = BRepPrimAPI_MakeSphere(gp_Pnt(8.0, 3.0, 15.0), 6.0).Shape();
  const TopoDS_Shape outside = BRepAlgoAPI_Cut(prism, ball).Shape();
  const TopoDS_Shape inside = BRepAlgoAPI_Common(prism, ball).Shape();
  const double exact = M_PI * 100.0 * 20.0;
  EXPECT_LT(relative(accurate_volume(prism), exact), 1e-9);
  const double cut = accurate_volume(outside), common = accurate_volume(inside);
  ASSERT_GT(common, 100.0);
  EXPECT_LT(relative(cut + common, exact), 2e-8);
  EXPECT_GT(relative(volume_of(outside) + volume_of(inside), exact), 1e-4);
  // Measuring leaves the bodies as they were.
  EXPECT_TRUE(BRepCheck_Analyzer(outside).IsValid());
  EXPECT_EQ(accurate_volume(outside), cut);
  // A placed (located) copy measures the same.
  gp_Trsf placement;
  placement.SetRotation(gp_Ax1(gp_Pnt(1.0, 2.0, 3.0), gp_Dir(1.0, 1.0, 0.0)), 0.7);
  placement.SetTranslationPart(gp_Vec(30.0, -5.0, 8.0));
  EXPECT_LT(relative(accurate_volume(outside.Moved(TopLoc_Location(placement))), cut), 1e-8);
}

TEST(BodyChecks, AccurateVolumeOfABoxCutByASplineFace) {
  const BumpySheet sheet = bumpy_sheet();
  const TopoDS_Face face = BRepBuilderAPI_MakeFace(sheet.surface, 1e-7);
  const TopoDS_Shape below = BRepPrimAPI_MakeHalfSpace(face, gp_Pnt(5.0, 5.0, -100.0)).Solid();
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(10.0, 10.0, 10.0).Shape();
  const TopoDS_Shape lower = BRepAlgoAPI_Common(box, below).Shape();
  const TopoDS_Shape upper = BRepAlgoAPI_Cut(box, below).Shape();
  const double exact = sheet.volume_under_square();
  ASSERT_GT(exact, 100.0);
  // The Boolean approximates the sheet's section curves with the box's
  // sides (~1e-7 mm): that, not the integration, limits the pieces to ~1e-10.
  const double v_lower = accurate_volume(lower), v_upper = accurate_volume(upper);
  EXPECT_LT(relative(v_lower, exact), 1e-9);
  EXPECT_LT(relative(v_upper, 1000.0 - exact), 1e-9);
  EXPECT_LT(relative(v_lower + v_upper, 1000.0), 1e-9);
}

TEST(BodyChecks, AccurateVolumeOfTheToothbrushSplitByABall) {
  const BrepPart part = make_toothbrush_part();
  const TopoDS_Shape& brush = part.impl().shape;
  // A ball through the neck: its pieces have trimmed high-degree B-spline
  // faces, as a split's bodies do.
  const TopoDS_Shape ball = BRepPrimAPI_MakeSphere(gp_Pnt(120.0, 0.0, 0.0), 6.0).Shape();
  const TopoDS_Shape outside = BRepAlgoAPI_Cut(brush, ball).Shape();
  const TopoDS_Shape inside = BRepAlgoAPI_Common(brush, ball).Shape();
  const double whole = accurate_volume(brush);
  const double cut = accurate_volume(outside), common = accurate_volume(inside);
  ASSERT_GT(common, 10.0);
  EXPECT_LT(relative(cut + common, whole), 1e-10);
  // The plain Gauss rule is measurably off on the same pieces.
  EXPECT_GT(relative(volume_of(inside), common), 1e-5);
  EXPECT_GT(relative(volume_of(outside) + volume_of(inside), volume_of(brush)), 1e-6);
}

TEST(BodyChecks, AccurateVolumeOfNothingIsZero) {
  const TopoDS_Shape apart =
      BRepAlgoAPI_Common(BRepPrimAPI_MakeBox(1.0, 1.0, 1.0).Shape(),
                         BRepPrimAPI_MakeSphere(gp_Pnt(10.0, 0.0, 0.0), 1.0).Shape())
          .Shape();
  EXPECT_EQ(accurate_volume(apart), 0.0);
}

TEST(BodyChecks, TwoTouchingBoxes) {
  const TopoDS_Shape left = BRepPrimAPI_MakeBox(gp_Pnt(0.0, 0.0, 0.0), 4.0, 3.0, 2.0).Shape();
  const TopoDS_Shape right = BRepPrimAPI_MakeBox(gp_Pnt(4.0, 0.0, 0.0), 5.0, 3.0, 2.0).Shape();
  const BrepPart bodies =
      make_bodies({left, right}, {BrepBodyInfo{"left", {}, {}}, BrepBodyInfo{"right", {}, {}}});
  const SplitReport report = check_bodies(bodies, 24.0 + 30.0);
  ASSERT_EQ(report.bodies.size(), 2u);
  EXPECT_EQ(report.bodies[0].name, "left");
  EXPECT_NEAR(report.bodies[0].volume, 24.0, 1e-10);
  EXPECT_NEAR(report.bodies[1].volume, 30.0, 1e-10);
  for (const BodyReport& b : report.bodies) {
    EXPECT_TRUE(b.valid) << b.name;
    EXPECT_TRUE(b.closed) << b.name;
  }
  EXPECT_LT(report.volume_sum_error, 1e-12);
  EXPECT_NEAR(report.overlap_volume, 0.0, 1e-10);
  // A wrong input volume shows in the sum error.
  EXPECT_NEAR(check_bodies(bodies, 60.0).volume_sum_error, 0.1, 1e-12);
}

TEST(BodyChecks, BodiesCheckedAgainstTheirPartShareItsFaces) {
  // A box split by a ball: the bodies keep most of the box's faces (shared
  // with the part as it was), and the cut's side of the ball is reversed.
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(10.0, 10.0, 10.0).Shape();
  const TopoDS_Shape ball = BRepPrimAPI_MakeSphere(gp_Pnt(10.0, 5.0, 5.0), 3.0).Shape();
  const TopoDS_Shape outside = BRepAlgoAPI_Cut(box, ball).Shape();
  const TopoDS_Shape inside = BRepAlgoAPI_Common(box, ball).Shape();
  const BrepPart bodies = make_bodies(
      {outside, inside}, {BrepBodyInfo{"outside", {}, {}}, BrepBodyInfo{"inside", {}, {}}});
  const SplitReport report = check_bodies(bodies, box);
  ASSERT_EQ(report.bodies.size(), 2u);
  const double half_ball = 0.5 * 4.0 / 3.0 * M_PI * 27.0;
  EXPECT_NEAR(report.input_volume, 1000.0, 1e-9);
  EXPECT_NEAR(report.bodies[0].volume, 1000.0 - half_ball, 1e-7);
  EXPECT_NEAR(report.bodies[1].volume, half_ball, 1e-7);
  EXPECT_LT(report.volume_sum_error, 1e-9);
  // The same bodies measured on their own give the same volumes.
  EXPECT_NEAR(report.bodies[0].volume, check_bodies(bodies, 0.0).bodies[0].volume, 1e-9);
  EXPECT_NEAR(report.bodies[1].volume, check_bodies(bodies, 0.0).bodies[1].volume, 1e-9);
  // Against a part that is not theirs, the sum says so.
  const TopoDS_Shape bigger = BRepPrimAPI_MakeBox(10.0, 10.0, 11.0).Shape();
  EXPECT_NEAR(check_bodies(bodies, bigger).volume_sum_error, 0.1 / 1.1, 1e-9);
}

}  // namespace
}  // namespace shotpaint
