// Reading a mesh file into (points, triangles) arrays.
#include <pybind11/stl/filesystem.h>

#include "arrays.h"
#include "bindings.h"
#include "shotpaint/geometry/io/mesh_io.h"

namespace py = pybind11;

namespace shotpaint::python {

void bind_meshes(py::module_& m) {
  m.def(
      "read_mesh",
      [](const std::filesystem::path& path) {
        TriangleMesh mesh;
        {
          py::gil_scoped_release unlocked;
          mesh = read_mesh(path);
        }
        return py::make_tuple(to_array(mesh.positions), to_array(mesh.triangles));
      },
      py::arg("path"));
}

}  // namespace shotpaint::python
