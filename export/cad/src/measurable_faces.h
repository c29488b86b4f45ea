// Inside the B-rep translation units only: bodies whose volume FreeCAD
// measures right.
#pragma once

#include <TopoDS_Shape.hxx>

namespace shotpaint {

// FreeCAD's Shape.Volume is OCCT's plain Gauss rule (BRepGProp's
// VolumeProperties without a tolerance): a fixed number of points per face
// and per edge, at most 61, whatever the number of the surface's or the
// edge's spans. A split's side wall (a spline of degree 14 with 33 spans
// round a skin's border) or a border edge of 44 cubic spans is then
// integrated with far too few points (a skin's volume 7 % off). Such a body
// is returned with every face cut at its surface's knots and every edge at
// its curves' knots, so that each piece has one span to integrate, and
// healed (ShapeFix) so that it stays valid; that plain rule then agrees with
// the body's volume `exact` (as accurate_volume) to ~1e-8. A body it already
// measures right within `tolerance` (relative), or one the cuts would not keep
// valid and closed or not bring closer, is returned as it was.
TopoDS_Shape with_measurable_faces(const TopoDS_Shape& body, double exact,
                                   double tolerance = 1e-8);

}  // namespace shotpaint
