// The resolution a trim should work at when the caller does not give one:
// the painting's own, read off the region's boundary leaves.
#pragma once

#include <string>

#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/subdivision_forest.h"

namespace shotpaint {

// d' (TrimOptions::max_edge_length) matching the painting: the median longest
// edge of the region's leaves that border another material. Painting refined
// the boundary leaves until their longest edge was under the brush's d', so
// their longest edges lie between d'/sqrt(2) and d'; the median ignores the few
// left smaller by conforming refinement or larger along coarse triangles.
// Throws InvalidInputError, naming the region as `region_name` (default
// "material N"), when nothing is painted, when the region is nowhere on the
// part (the message lists the materials there are) or when it meets no other
// material: in each case there is no boundary to trim.
double trim_edge_length(const SubdivisionForest& forest, Material region,
                        const std::string& region_name = "");

}  // namespace shotpaint
