// `_shotpaint`: the C++ kernel for Python (the FreeCAD workbench and
// scripts). The `shotpaint` package around it checks arguments and documents
// the API; this module is its private half.
#include <pybind11/stl.h>

#include "bindings.h"
#include "material_lists.h"
#include "shotpaint/export/split/split_options.h"
#include "shotpaint/geometry/types.h"

PYBIND11_MODULE(_shotpaint, m) {
  m.doc() = "Shotpaint's C++ kernel (use the shotpaint package, not this module)";
  // The kernel's limits and names, so Python never keeps copies of its own.
  m.attr("MATERIAL_COUNT") = shotpaint::kMaterialCount;
  m.attr("MATERIALS_IN_3MF") = shotpaint::kMaterialsIn3mf;
  m.attr("SPLIT_MODES") = pybind11::tuple(pybind11::cast(shotpaint::split_mode_names()));
  m.attr("CUT_SURFACES") = pybind11::tuple(pybind11::cast(shotpaint::cut_surface_names()));
  m.def(
      "default_materials", [] { return shotpaint::python::to_list(shotpaint::MaterialTable{}); },
      "The kernel's materials before any are named: dicts id, name, color.");
  shotpaint::python::bind_errors(m);
  shotpaint::python::bind_meshes(m);
  shotpaint::python::bind_painting(m);
  shotpaint::python::bind_boundaries(m);
  shotpaint::python::bind_trim(m);
  shotpaint::python::bind_cad(m);
  shotpaint::python::bind_mesh_split(m);
  shotpaint::python::bind_haptics(m);
}
