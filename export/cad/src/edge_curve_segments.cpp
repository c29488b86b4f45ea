#include "edge_curve_segments.h"

#include <BRepBuilderAPI_Copy.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_Surface.hxx>
#include <Precision.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <algorithm>

namespace shotpaint {
namespace {

// The segment of a B-spline over [first, last] when that is less than all of
// it; the curve itself otherwise (and for any other kind of curve).
template <class Spline, class Curve>
Handle(Curve) segment(const Handle(Curve) & curve, double first, double last) {
  const Handle(Spline) spline = Handle(Spline)::DownCast(curve);
  if (spline.IsNull()) return curve;
  const double span = spline->LastParameter() - spline->FirstParameter();
  const double eps = Precision::PConfusion() * std::max(1.0, span);
  if (last - first >= span - eps) return curve;  // all of it (or a whole period)
  if (!spline->IsPeriodic() &&
      (first < spline->FirstParameter() - eps || last > spline->LastParameter() + eps)) {
    return curve;
  }
  const Handle(Spline) copy = Handle(Spline)::DownCast(spline->Copy());
  copy->Segment(first, last);
  return Handle(Curve)(copy);
}

void cut_edge(const TopoDS_Edge& edge, const TopTools_IndexedMapOfShape& faces) {
  BRep_Builder builder;
  const double tolerance = BRep_Tool::Tolerance(edge);
  double first, last;
  TopLoc_Location location;
  const Handle(Geom_Curve) curve = BRep_Tool::Curve(edge, location, first, last);
  if (!curve.IsNull()) {
    const Handle(Geom_Curve) cut = segment<Geom_BSplineCurve>(curve, first, last);
    if (cut != curve) {
      builder.UpdateEdge(edge, cut, location, tolerance);
      builder.Range(edge, first, last, /*Only3d=*/true);
    }
  }
  for (int i = 1; i <= faces.Extent(); ++i) {
    const TopoDS_Face face = TopoDS::Face(faces(i).Oriented(TopAbs_FORWARD));
    TopLoc_Location at;
    const Handle(Geom_Surface) surface = BRep_Tool::Surface(face, at);
    const TopoDS_Edge forward = TopoDS::Edge(edge.Oriented(TopAbs_FORWARD));
    double a, b;
    const Handle(Geom2d_Curve) on = BRep_Tool::CurveOnSurface(forward, face, a, b);
    if (on.IsNull()) continue;
    const Handle(Geom2d_Curve) cut_on = segment<Geom2d_BSplineCurve>(on, a, b);
    if (BRep_Tool::IsClosed(forward, face)) {  // a seam: a curve for each side
      const Handle(Geom2d_Curve) other =
          BRep_Tool::CurveOnSurface(TopoDS::Edge(forward.Reversed()), face, a, b);
      const Handle(Geom2d_Curve) cut_other = segment<Geom2d_BSplineCurve>(other, a, b);
      if (cut_on != on || cut_other != other) {
        builder.UpdateEdge(forward, cut_on, cut_other, surface, at, tolerance);
        builder.Range(forward, surface, at, a, b);
      }
    } else if (cut_on != on) {
      builder.UpdateEdge(forward, cut_on, surface, at, tolerance);
      builder.Range(forward, surface, at, a, b);
    }
  }
}

}  // namespace

TopoDS_Shape with_edge_curve_segments(const TopoDS_Shape& shape) {
  try {
    // A copy of the topology only: its edges get new curves, the shape's
    // own keep theirs.
    const TopoDS_Shape copy = BRepBuilderAPI_Copy(shape, /*copyGeom=*/false).Shape();
    TopTools_IndexedDataMapOfShapeListOfShape faces_of;
    TopExp::MapShapesAndAncestors(copy, TopAbs_EDGE, TopAbs_FACE, faces_of);
    for (int i = 1; i <= faces_of.Extent(); ++i) {
      TopTools_IndexedMapOfShape faces;
      for (const TopoDS_Shape& f : faces_of(i)) faces.Add(f);
      cut_edge(TopoDS::Edge(faces_of.FindKey(i)), faces);
    }
    return copy;
  } catch (const Standard_Failure&) {
    return shape;
  }
}

}  // namespace shotpaint
