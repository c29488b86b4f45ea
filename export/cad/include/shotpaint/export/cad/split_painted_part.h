// The whole route from a painting on a CAD part to the part's bodies, as the
// command line, the Python module, the workbench and the benchmarks run it:
// the painting must lie on the part, its smooth boundaries are made
// (smooth_painting_boundaries) and the part is split along them (split_part).
#pragma once

#include <string>

#include "shotpaint/export/cad/brep_split.h"
#include "shotpaint/geometry/boundary/painting_boundaries.h"

namespace shotpaint {

// The rule for "this painting was made on this part": every vertex of the
// painting's base mesh lies within 2 x the tessellation's deflection
// (+ 1e-6 of the part's diagonal) of the tessellation's surface, and every
// vertex of the tessellation as near the painting's. A painting saved from
// this tessellation (a 3MF) or made on another tessellation of the same part
// passes; one made on another part, or on a piece of this one, does not. Throws
// InvalidInputError "<what>: the painting lies elsewhere than <part_name>
// (...); paint a tessellation of this part".
void require_painting_on_part(const PaintedMesh& painting, const TessellatedPart& part,
                              const std::string& what, const std::string& part_name);

struct PaintedPartSplit {
  PaintingBoundaries boundaries;  // what the part was split along
  BrepSplitResult split;
};

// require_painting_on_part, smooth_painting_boundaries and split_part, in
// that order; options.on_step hears every step of the last two. Throws what
// they throw (messages start with "split:").
PaintedPartSplit split_painted_part(const BrepPart& part, const TessellatedPart& mesh,
                                    PaintedMesh& painting, const MaterialTable& materials,
                                    const SplitOptions& options,
                                    const PaintingBoundaryOptions& boundaries = {});

}  // namespace shotpaint
