// The parts the split benchmarks run on, each with its fixed painting, and
// the pipeline `shotpaint split` runs on them (read, tessellate, paint,
// filter + trace + smooth), step by step, so split_bench can time each step
// and split_case can export what the FreeCAD route needs.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "brep_part.h"
#include "brep_tessellation.h"
#include "shotpaint/geometry/boundary_curves.h"
#include "shotpaint/geometry/leaf_mesh.h"
#include "shotpaint/geometry/painted_mesh.h"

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

struct TracedCase {
  LeafMesh leaves;
  std::vector<SmoothBoundary> curves;
};

// As `shotpaint split` does after painting: sharp corners filtered as one
// undo step, the leaves extracted, the boundaries traced and smoothed.
TracedCase filter_and_trace(PaintedMesh& painted);

// Area-weighted mean normal of the leaves painted with `material` (unit
// length): the cut direction split_part picks when none is given.
Vec3 painted_mean_normal(const LeafMesh& leaves, Material material);

}  // namespace shotpaint::bench
