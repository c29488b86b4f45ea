// Inside the B-rep translation units only: the checks every split result
// goes through, and the pieces of a split that more than one mode uses.
#pragma once

#include <vector>

#include <TopoDS_Shape.hxx>
#include <TopoDS_Face.hxx>

#include "brep_part.h"
#include "split_report.h"

namespace shotpaint {

// Per body: valid (BRepCheck_Analyzer), closed (every shell without free
// edges), volume (as accurate_volume, all bodies measured about one point);
// for the whole: the volumes' sum against `input_volume` and the volume every
// pair of bodies shares (one Boolean common per pair).
SplitReport check_bodies(const BrepPart& bodies, double input_volume);

struct ThicknessSamples {
  std::vector<double> values;  // one per ray that met the inner face
  double min = 0.0, median = 0.0, max = 0.0;
};

// A skin's thickness: rays from the centres of the patch's triangles (a
// light mesh of `patch`, the skin's outer faces) straight inward, to where
// they meet the skin's inner face. Hits on the side walls (at the patch's
// border, met at a slant) are left out.
ThicknessSamples skin_thickness(const TopoDS_Shape& skin, const std::vector<TopoDS_Shape>& patch,
                                double thickness);

// The solids of a shape, in map order.
std::vector<TopoDS_Shape> solids_of(const TopoDS_Shape& shape);

double volume_of(const TopoDS_Shape& shape);  // OCCT's Gauss rule: fast, ~1e-3
// Face by face Gauss-Kronrod to 1e-12 of each face's share: ~1e-12 of the
// volume in well under a second a body. 0 for a shape without faces.
double accurate_volume(const TopoDS_Shape& shape);

}  // namespace shotpaint
