// `_shotpaint`: the C++ kernel for Python (the FreeCAD workbench and
// scripts). The `shotpaint` package around it checks arguments and documents
// the API; this module is its private half.
#include "bindings.h"

PYBIND11_MODULE(_shotpaint, m) {
  m.doc() = "Shotpaint's C++ kernel (use the shotpaint package, not this module)";
  shotpaint::python::bind_errors(m);
  shotpaint::python::bind_meshes(m);
  shotpaint::python::bind_painting(m);
  shotpaint::python::bind_boundaries(m);
  shotpaint::python::bind_trim(m);
  shotpaint::python::bind_cad(m);
  shotpaint::python::bind_mesh_split(m);
  shotpaint::python::bind_haptics(m);
}
