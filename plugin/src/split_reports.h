// What a split reports, as Python dicts (the same keys as `shotpaint split
// --report`).
#pragma once

#include <pybind11/pybind11.h>

#include <vector>

#include "shotpaint/geometry/triangle_mesh.h"
#include "split_report.h"

namespace shotpaint::python {

pybind11::dict to_dict(const SplitReport& report);

// Parses "skin" / "cut"; throws InvalidInputError for anything else.
SplitMode split_mode_of(const std::string& text);

// A cut direction: empty gives zero (each region's mean normal), else three
// finite numbers not all zero, normalised; throws InvalidInputError otherwise.
Vec3 split_direction_of(const std::vector<double>& xyz);

}  // namespace shotpaint::python
