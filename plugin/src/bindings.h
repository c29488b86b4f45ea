// The pieces of the `_shotpaint` extension module, each bound in its own
// translation unit; module.cpp calls them in order.
#pragma once

#include <pybind11/pybind11.h>

namespace shotpaint::python {

// The kernel's typed exceptions as Python exception classes.
void bind_errors(pybind11::module_& m);
// Reading meshes into arrays.
void bind_meshes(pybind11::module_& m);
// A painting: strokes, undo/redo, the leaf mesh, saving it as text.
void bind_painting(pybind11::module_& m);
// Boundary tracing and smoothing, and repainting to the smooth curves.
void bind_boundaries(pybind11::module_& m);
// The semi-automatic trim of a region's boundary onto a drawn line.
void bind_trim(pybind11::module_& m);
// CAD parts (B-rep through BRep text), their tessellation and split.
void bind_cad(pybind11::module_& m);
// Splitting a painted closed mesh.
void bind_mesh_split(pybind11::module_& m);
// A haptic session: the force loop and the paint loop on a painting.
void bind_haptics(pybind11::module_& m);

}  // namespace shotpaint::python
