// The parts the split benchmarks run on, each with its fixed painting, read
// and painted as `shotpaint split` does, so split_bench can time each step of
// the pipeline (smooth_painting_boundaries, then split_part) and split_case
// can export what the FreeCAD route needs.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "shotpaint/export/cad/brep_part.h"
#include "shotpaint/export/cad/brep_tessellation.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace shotpaint::bench {

struct SplitCase {
  std::string name;            // "toothbrush", "screw", "linkrods"
  std::filesystem::path file;  // the STEP file; empty for the generated toothbrush
  std::string painted_where;   // which face the stroke paints, for the docs
  // One stroke: a sample at the surface point nearest each of these points.
  std::vector<Vec3> above;
  double radius = 0.0;   // tool radius, model units
  double thickness = 0;  // skin thickness, model units
};

// The three parts, in a fixed order.
const std::vector<SplitCase>& split_cases();

// Reads the part (or generates the toothbrush) and checks it is valid solids.
BrepPart load_case_part(const SplitCase& c);

// The case's stroke, its samples on `painted`'s surface, material 1.
Stroke case_stroke(const SplitCase& c, const PaintedMesh& painted);

// Paints the stroke on a fresh painted mesh of `mesh` and settles it.
std::unique_ptr<PaintedMesh> paint_case(const SplitCase& c, const TessellatedPart& mesh);

}  // namespace shotpaint::bench
