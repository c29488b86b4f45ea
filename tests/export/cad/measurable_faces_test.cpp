#include "measurable_faces.h"

#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <GProp_GProps.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <Geom_BSplineCurve.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <TopExp_Explorer.hxx>
#include <cmath>

#include "body_checks.h"

namespace shotpaint {
namespace {

int faces_of(const TopoDS_Shape& shape) {
  int n = 0;
  for (TopExp_Explorer e(shape, TopAbs_FACE); e.More(); e.Next()) ++n;
  return n;
}

// A wavy ring of radius ~10 through 96 points (a periodic cubic: 96 spans),
// extruded 2 high. Its side wall is one face of 96 spans, as a skin's side
// wall round a painted border is.
TopoDS_Shape wavy_prism() {
  const int n = 96;
  Handle(TColgp_HArray1OfPnt) points = new TColgp_HArray1OfPnt(1, n);
  for (int i = 1; i <= n; ++i) {
    const double a = 2.0 * M_PI * (i - 1) / n;
    const double r = 10.0 + 0.8 * std::sin(7.0 * a);
    points->SetValue(i, gp_Pnt(r * std::cos(a), r * std::sin(a), 0.0));
  }
  GeomAPI_Interpolate through(points, /*periodic=*/Standard_True, 1e-9);
  through.Perform();
  const TopoDS_Wire ring = BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(through.Curve()));
  const TopoDS_Face disc = BRepBuilderAPI_MakeFace(ring, /*OnlyPlane=*/Standard_True);
  return BRepPrimAPI_MakePrism(disc, gp_Vec(0.0, 0.0, 2.0)).Shape();
}

TEST(MeasurableFaces, AWallOfManySpansIsCutSoThatThePlainGaussRuleMeasuresIt) {
  const TopoDS_Shape body = wavy_prism();
  ASSERT_TRUE(BRepCheck_Analyzer(body).IsValid());
  const double exact = accurate_volume(body);
  // OCCT's plain rule (FreeCAD's Shape.Volume) is visibly off on it.
  ASSERT_GT(std::abs(volume_of(body) - exact), 1e-5 * exact);
  const TopoDS_Shape cut = with_measurable_faces(body, exact);
  EXPECT_TRUE(BRepCheck_Analyzer(cut).IsValid());
  EXPECT_GT(faces_of(cut), faces_of(body));
  EXPECT_NEAR(volume_of(cut), exact, 1e-8 * exact);
  // The same solid: its accurate volume is as before.
  EXPECT_NEAR(accurate_volume(cut), exact, 1e-9 * exact);
}

TEST(MeasurableFaces, VolumeOfIsOcctsPlainRuleAsFreeCadCallsIt) {
  // volume_of shares the faces out between threads; the sum must be what
  // BRepGProp::VolumeProperties (FreeCAD's Shape.Volume) gives, errors and
  // all, on the wall it mismeasures and on the same wall cut at its spans.
  const TopoDS_Shape body = wavy_prism();
  const TopoDS_Shape cut = with_measurable_faces(body, accurate_volume(body));
  for (const TopoDS_Shape& shape : {body, cut}) {
    GProp_GProps props;
    BRepGProp::VolumeProperties(shape, props);
    EXPECT_NEAR(volume_of(shape), props.Mass(), 1e-12 * props.Mass());
  }
}

TEST(MeasurableFaces, ABodyThePlainRuleMeasuresIsLeftAlone) {
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(3.0, 4.0, 5.0).Shape();
  const TopoDS_Shape same = with_measurable_faces(box, 60.0);
  EXPECT_TRUE(same.IsSame(box));
  EXPECT_EQ(faces_of(same), 6);
}

}  // namespace
}  // namespace shotpaint
