// The material palette from Python: a list of {"id", "name", "color"}
// dicts over the sixteen defaults.
#pragma once

#include <pybind11/pybind11.h>

#include "shotpaint/geometry/materials.h"

namespace shotpaint::python {

// Throws InvalidInputError naming the entry that is not a dict with an int
// "id" in 0..15, or whose "name" is not a string or "color" not "#rrggbb".
MaterialTable materials_from(const pybind11::list& entries);

pybind11::list to_list(const MaterialTable& table);

}  // namespace shotpaint::python
