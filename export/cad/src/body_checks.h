// Inside the B-rep translation units only: the checks every split result
// goes through, and the pieces of a split that more than one mode uses.
#pragma once

#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <vector>

#include "shotpaint/export/cad/brep_part.h"
#include "shotpaint/export/split/split_report.h"

namespace shotpaint {

// Per body: valid (BRepCheck_Analyzer), closed (every shell without free
// edges), volume (as accurate_volume, all bodies measured about one point);
// for the whole: the volumes' sum against `input_volume` and the volume every
// pair of bodies shares (one Boolean common per pair).
SplitReport check_bodies(const BrepPart& bodies, double input_volume);
// The same against the part the bodies were split from, measured about the
// same point. Faces the bodies share with it are integrated once.
SplitReport check_bodies(const BrepPart& bodies, const TopoDS_Shape& input);

struct ThicknessSamples {
  std::vector<double> values;  // one per ray that met the inner face
  double min = 0.0, median = 0.0, max = 0.0;
};

// A skin's thickness: rays from points spread over the patch's triangles (a
// light mesh of `patch`, the skin's outer faces; at least 32 points a face)
// straight inward, to where
// they meet the skin's inner face. Hits on the side walls (at the patch's
// border, met at a slant) are left out.
ThicknessSamples skin_thickness(const TopoDS_Shape& skin, const std::vector<TopoDS_Shape>& patch,
                                double thickness);

// Every shell of the shape closed (no free edges).
bool shells_closed(const TopoDS_Shape& shape);

// The solids of a shape, in map order.
std::vector<TopoDS_Shape> solids_of(const TopoDS_Shape& shape);

// OCCT's plain Gauss rule (FreeCAD's Shape.Volume, BRepGProp::VolumeProperties):
// fast, but off by up to 13 % on spline faces of many spans (measurable_faces.h);
// its faces measured in parallel.
double volume_of(const TopoDS_Shape& shape);
// Face by face Gauss-Kronrod to 1e-9 of each face's share: exact on analytic
// faces, ~1e-10 on spline ones. 0 for a shape without faces.
double accurate_volume(const TopoDS_Shape& shape);

}  // namespace shotpaint
