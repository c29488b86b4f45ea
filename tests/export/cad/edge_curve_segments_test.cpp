#include "edge_curve_segments.h"

#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRep_Tool.hxx>
#include <GC_MakeSegment.hxx>
#include <Geom_BSplineCurve.hxx>
#include <GeomAPI_PointsToBSpline.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <cmath>

#include "body_checks.h"

namespace shotpaint {
namespace {

// A wavy spline from x = 0 to 10, of which an edge takes [2, 7] only, closed
// into a face by straight edges and extruded: the spline edge (in space, and
// on the bottom face and the side wall) carries the whole curve.
TopoDS_Shape prism_on_part_of_a_curve(Handle(Geom_BSplineCurve) & whole, double& first,
                                      double& last) {
  TColgp_Array1OfPnt points(1, 21);
  for (int i = 1; i <= 21; ++i) {
    const double x = 0.5 * (i - 1);
    points.SetValue(i, gp_Pnt(x, 0.3 * std::sin(x), 0.0));
  }
  whole = GeomAPI_PointsToBSpline(points).Curve();
  first = whole->FirstParameter() + 0.2 * (whole->LastParameter() - whole->FirstParameter());
  last = whole->FirstParameter() + 0.7 * (whole->LastParameter() - whole->FirstParameter());
  const TopoDS_Edge part = BRepBuilderAPI_MakeEdge(whole, first, last);
  const gp_Pnt a = whole->Value(first), b = whole->Value(last);
  const gp_Pnt c(b.X(), 5.0, 0.0), d(a.X(), 5.0, 0.0);
  BRepBuilderAPI_MakeWire wire(part);
  wire.Add(BRepBuilderAPI_MakeEdge(b, c));
  wire.Add(BRepBuilderAPI_MakeEdge(c, d));
  wire.Add(BRepBuilderAPI_MakeEdge(d, a));
  const TopoDS_Face face = BRepBuilderAPI_MakeFace(wire.Wire(), /*OnlyPlane=*/Standard_True);
  return BRepPrimAPI_MakePrism(face, gp_Vec(0.0, 0.0, 1.0)).Shape();
}

TEST(EdgeCurveSegments, EachEdgeGetsOnlyItsOwnStretchOfTheCurveAndTheSolidStaysTheSame) {
  Handle(Geom_BSplineCurve) whole;
  double first = 0.0, last = 0.0;
  const TopoDS_Shape prism = prism_on_part_of_a_curve(whole, first, last);
  ASSERT_TRUE(BRepCheck_Analyzer(prism).IsValid());
  const TopoDS_Shape cut = with_edge_curve_segments(prism);
  EXPECT_TRUE(BRepCheck_Analyzer(cut).IsValid());
  EXPECT_NEAR(accurate_volume(cut), accurate_volume(prism), 1e-9 * accurate_volume(prism));
  TopTools_IndexedMapOfShape edges;
  TopExp::MapShapes(cut, TopAbs_EDGE, edges);
  int splines = 0;
  for (int i = 1; i <= edges.Extent(); ++i) {
    double a, b;
    const Handle(Geom_BSplineCurve) spline =
        Handle(Geom_BSplineCurve)::DownCast(BRep_Tool::Curve(TopoDS::Edge(edges(i)), a, b));
    if (spline.IsNull()) continue;
    ++splines;
    // The curve is the edge's stretch, with the parameters it had.
    EXPECT_NEAR(spline->FirstParameter(), a, 1e-12);
    EXPECT_NEAR(spline->LastParameter(), b, 1e-12);
    EXPECT_NEAR(a, first, 1e-12);
    EXPECT_NEAR(b, last, 1e-12);
  }
  EXPECT_EQ(splines, 2);  // the bottom's and the top's
  // The part given is left as it was.
  double a, b;
  TopTools_IndexedMapOfShape before;
  TopExp::MapShapes(prism, TopAbs_EDGE, before);
  for (int i = 1; i <= before.Extent(); ++i) {
    const Handle(Geom_BSplineCurve) spline =
        Handle(Geom_BSplineCurve)::DownCast(BRep_Tool::Curve(TopoDS::Edge(before(i)), a, b));
    if (!spline.IsNull()) EXPECT_NEAR(spline->LastParameter(), whole->LastParameter(), 1e-12);
  }
}

}  // namespace
}  // namespace shotpaint
