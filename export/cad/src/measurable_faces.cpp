#include "measurable_faces.h"

#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_Copy.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <Bnd_Box.hxx>
#include <ShapeFix_Face.hxx>
#include <ShapeFix_Shape.hxx>
#include <ShapeFix_Wireframe.hxx>
#include <ShapeUpgrade_ShapeDivideContinuity.hxx>
#include <Standard_Failure.hxx>
#include <cmath>

#include "body_checks.h"

namespace shotpaint {
namespace {

// Edges shorter than this share of the body's size, left where a knot lies
// next to a vertex, are merged into their neighbours: a STEP reader drops
// edges below the file's precision and would change the face with them.
constexpr double kShortestEdge = 1e-6;

double size_of(const TopoDS_Shape& shape) {
  Bnd_Box box;
  BRepBndLib::Add(shape, box, /*useTriangulation=*/false);
  return box.IsVoid() ? 0.0 : std::sqrt(box.SquareExtent());
}

}  // namespace

TopoDS_Shape with_measurable_faces(const TopoDS_Shape& body, double exact, double tolerance) {
  const double before = std::abs(volume_of(body) - exact);
  if (before <= tolerance * std::abs(exact)) return body;
  try {
    // Continuity CN asked of every surface, curve and curve on a surface: a
    // B-spline falls short of it at each inner knot, and is cut there.
    // A copy of the topology: the healing below works on edges in place,
    // and most of them are the part's own and the other bodies'.
    const TopoDS_Shape own = BRepBuilderAPI_Copy(body, /*copyGeom=*/false).Shape();
    ShapeUpgrade_ShapeDivideContinuity divide(own);
    divide.SetSurfaceCriterion(GeomAbs_CN);
    divide.SetBoundaryCriterion(GeomAbs_CN);
    divide.SetPCurveCriterion(GeomAbs_CN);
    if (!divide.Perform()) return body;
    ShapeFix_Wireframe wireframe(divide.Result());
    wireframe.SetPrecision(kShortestEdge * size_of(body));
    wireframe.ModeDropSmallEdges() = Standard_True;
    wireframe.FixSmallEdges();
    // The cuts leave edges whose curves no longer share their parameters:
    // that is all there is to heal (the solid's and the wires' own fixes
    // took 80 % of the time on linkrods.step's substrate, for nothing).
    ShapeFix_Shape fix(wireframe.Shape());
    fix.FixSolidMode() = Standard_False;
    fix.FixFaceTool()->FixWireMode() = Standard_False;
    fix.Perform();
    const TopoDS_Shape cut = fix.Shape();
    if (!BRepCheck_Analyzer(cut, Standard_True, /*theIsParallel=*/Standard_True).IsValid() ||
        !shells_closed(cut)) {
      return body;
    }
    if (std::abs(volume_of(cut) - exact) >= before) return body;
    return cut;
  } catch (const Standard_Failure&) {
    return body;
  }
}

}  // namespace shotpaint
