// Inside the B-rep translation units only: edges whose curves are their own.
#pragma once

#include <TopoDS_Shape.hxx>

namespace shotpaint {

// A copy of `shape` in which each edge's B-spline curves (in space and on its
// faces) are cut to the edge's own range (Segment keeps their parameters, so
// ranges and SameParameter hold as before). Edges cut from one curve (a
// boundary crossing part edges, a face cut at its spans) otherwise each carry
// the whole curve and a range in it. BRep text keeps that range; STEP keeps
// only the whole curve and its end points, and a reader takes the range back
// by projecting them, to within the edge's tolerance. OCCT's volume of a
// STEP body read so was 8e-4 off (FreeCAD, screw.step); with segments it is
// each edge's curve as written.
TopoDS_Shape with_edge_curve_segments(const TopoDS_Shape& shape);

}  // namespace shotpaint
