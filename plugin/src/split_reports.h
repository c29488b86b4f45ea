// What a split reports, as Python dicts (the same keys as `shotpaint split
// --report`).
#pragma once

#include <pybind11/pybind11.h>

#include "split_report.h"

namespace shotpaint::python {

pybind11::dict to_dict(const SplitReport& report);

// Parses "skin" / "cut"; throws InvalidInputError for anything else.
SplitMode split_mode_of(const std::string& text);

}  // namespace shotpaint::python
