// What a split reports, as Python dicts (the same keys as `shotpaint split
// --report`), and the split's options from Python's arguments.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "shotpaint/export/split/split_options.h"
#include "shotpaint/export/split/split_report.h"

namespace shotpaint::python {

pybind11::dict to_dict(const SplitReport& report);

// The split's options from the Python call's arguments, checked as the
// command line checks its own (parse_split_mode, check_thickness,
// user_direction): `direction` empty gives zero (each region's mean normal).
SplitOptions split_options_of(const std::string& mode, double thickness,
                              const std::vector<double>& direction, const std::string& surface);

}  // namespace shotpaint::python
