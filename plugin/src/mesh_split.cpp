// Splitting a painted closed mesh (a scan) into molding bodies, for Python:
// the regions are repainted to their smooth curves and split with CGAL
// (split_painted_mesh.h; this file never sees CGAL).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "arrays.h"
#include "bindings.h"
#include "material_lists.h"
#include "shotpaint/export/formats/bodies_3mf.h"
#include "shotpaint/export/formats/bodies_stl.h"
#include "shotpaint/export/mesh_split/split_painted_mesh.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/painted_mesh.h"
#include "split_reports.h"

namespace py = pybind11;

namespace shotpaint::python {
namespace {

MeshSplitResult split(PaintedMesh& painting, const py::list& materials, const std::string& mode,
                      double thickness, const std::vector<double>& direction,
                      const std::string& surface) {
  const SplitOptions o = split_options_of(mode, thickness, direction, surface);
  const MaterialTable table = materials_from(materials);
  py::gil_scoped_release unlocked;
  return std::move(split_painted_mesh(painting, table, o).split);
}

py::list bodies_of(const MeshSplitResult& r) {
  py::list out;
  for (const MeshBody& b : r.bodies) {
    py::dict d;
    d["name"] = b.name;
    d["material_id"] = int(b.material.id);
    d["material"] = b.material.name;
    d["color"] = format_hex_color(b.material.rgb);
    d["points"] = to_array(b.mesh.positions);
    d["triangles"] = to_array(b.mesh.triangles);
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_mesh_split(py::module_& m) {
  py::class_<MeshSplitResult>(m, "MeshSplit")
      .def("bodies", &bodies_of)
      .def("report", [](const MeshSplitResult& r) { return to_dict(r.report); })
      .def(
          "write_3mf",
          [](const MeshSplitResult& r, const std::filesystem::path& path) {
            py::gil_scoped_release unlocked;
            write_bodies_3mf(path, r.bodies);
          },
          py::arg("path"))
      .def(
          "write_stl",
          [](const MeshSplitResult& r, const std::filesystem::path& folder) {
            py::gil_scoped_release unlocked;
            write_bodies_stl(folder, r.bodies);
          },
          py::arg("folder"));
  m.def("split_mesh", &split, py::arg("painting"), py::arg("materials"), py::arg("mode"),
        py::arg("thickness"), py::arg("direction"), py::arg("surface"));
}

}  // namespace shotpaint::python
