// The semi-automatic trim (mesh-painting paper, Fig. 9c) on a live painting:
// a stretch of a region's boundary, between two points near it, moved onto a
// line drawn on the surface. One undo step, like a stroke.
#include <cmath>
#include <string>
#include <vector>

#include "arrays.h"
#include "bindings.h"
#include "shotpaint/geometry/boundary/boundary_trim.h"
#include "shotpaint/geometry/boundary/trim_resolution.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/painted_mesh.h"

namespace py = pybind11;

namespace shotpaint::python {
namespace {

Vec3 point_from(const PointArray& a, const std::string& what) {
  const std::vector<Vec3> p = points_from(a, what);
  if (p.size() != 1) {
    throw InvalidInputError(what + ": give one point (x, y, z), got " + std::to_string(p.size()));
  }
  return p.front();
}

py::dict trim(PaintedMesh& mesh, const PointArray& from, const PointArray& to,
              const PointArray& line, int region, double edge_length) {
  if (region < 0 || region >= kMaterialCount) {
    throw InvalidInputError("region: material " + std::to_string(region) + " is outside 0.." +
                            std::to_string(kMaterialCount - 1));
  }
  if (!(edge_length >= 0.0) || !std::isfinite(edge_length)) {
    throw InvalidInputError("edge_length must be a length >= 0 (0: the painting's own), got " +
                            std::to_string(edge_length));
  }
  TrimRequest request;
  request.from = point_from(from, "start");
  request.to = point_from(to, "end");
  request.line = points_from(line, "line");
  request.region = static_cast<Material>(region);
  TrimOptions options;
  TrimResult result;
  std::size_t leaves_before = 0;
  bool changed = false;
  {
    py::gil_scoped_release unlocked;
    mesh.settle();
    leaves_before = mesh.forest().leaf_count();
    const double own = trim_edge_length(mesh.forest(), request.region);
    options.max_edge_length = edge_length > 0.0 ? edge_length : own;
    changed = mesh.edit_as_step([&](SubdivisionForest& forest) {
      result = trim_boundary(forest, mesh.surface(), request, options);
    });
  }
  py::dict d;
  d["changed"] = changed;
  d["trimmed"] = result.trimmed;
  d["extended"] = result.extended;
  d["leaves_added"] = result.leaves_added;
  d["net_leaves"] =
      static_cast<long long>(mesh.forest().leaf_count()) - static_cast<long long>(leaves_before);
  d["other"] = int(result.other);
  d["stretch_length"] = result.stretch_length;
  d["edge_length"] = options.max_edge_length;
  return d;
}

}  // namespace

void bind_trim(py::module_& m) {
  m.def("trim_boundary", &trim, py::arg("painting"), py::arg("start"), py::arg("end"),
        py::arg("line"), py::arg("region"), py::arg("edge_length"));
}

}  // namespace shotpaint::python
