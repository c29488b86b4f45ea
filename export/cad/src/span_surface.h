// Inside the B-rep translation units only: the surfaces that cut a painted
// region off the part along its border (cut mode, --surface span).
#pragma once

#include <TopoDS_Face.hxx>
#include <string>
#include <vector>

#include "shotpaint/geometry/boundary/boundary_curves.h"

namespace shotpaint {

// The closed loops of region m's border, as points on the part
// (`on_part[i]` is curves[i]'s points on the part's faces): every closed
// curve with m on one side, and the open curves round m (ending where three
// materials meet) chained end to end, each walked with m on its left.
// `closed_curve`, when given, gets per loop the index of its closed curve,
// or -1 for a chain. Throws TopologyError when m's open curves do not chain
// into loops.
std::vector<std::vector<Vec3>> region_loops(const std::vector<SmoothBoundary>& curves,
                                            const std::vector<std::vector<Vec3>>& on_part,
                                            Material m, double diagonal,
                                            std::vector<int>* closed_curve = nullptr);

// A face spanning `loop` and reaching past it all round, so that it cuts
// through the part's surface near the loop: a disc of the loop's plane where
// the loop lies within 2 % of its size of one, else a quadratic patch
// fitted to the loop's heights over that plane. Throws TopologyError naming
// `name` when the loop strays from the patch by more than a quarter of its
// size (it is too twisted for one smooth surface).
TopoDS_Face span_face(const std::vector<Vec3>& loop, const std::string& name);

}  // namespace shotpaint
