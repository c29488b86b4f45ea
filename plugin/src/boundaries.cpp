// The boundaries between painted regions as smooth curves lying on the part
// (trace, key points, centripetal Catmull-Rom, projection onto the surface).
#include <pybind11/stl.h>

#include "arrays.h"
#include "bindings.h"
#include "shotpaint/geometry/boundary_curves.h"
#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/leaf_mesh.h"
#include "shotpaint/geometry/painted_mesh.h"

namespace py = pybind11;

namespace shotpaint::python {
namespace {

PaintedSide side_of(const std::string& text) {
  if (text == "left") return PaintedSide::kLeft;
  if (text == "right") return PaintedSide::kRight;
  if (text == "unknown") return PaintedSide::kUnknown;
  throw InvalidInputError("painted_side: \"" + text + "\" is none of left, right, unknown");
}

py::list boundaries_of(PaintedMesh& mesh, double spacing, double auto_spacing_edges,
                       double crease_angle_deg, const std::string& painted_side) {
  BoundaryOptions o;
  o.spacing = spacing;
  o.auto_spacing_edges = auto_spacing_edges;
  o.crease_angle_deg = crease_angle_deg;
  o.painted_side = side_of(painted_side);
  std::vector<SmoothBoundary> curves;
  {
    py::gil_scoped_release unlocked;
    mesh.settle();
    const LeafMesh leaves = extract_leaf_mesh(mesh.forest());
    curves = smooth_boundaries(leaves, mesh.surface(), o);
  }
  py::list out;
  for (const SmoothBoundary& c : curves) {
    py::dict d;
    d["points"] = to_array(c.points);
    d["traced"] = to_array(c.traced.points);
    d["closed"] = c.traced.closed;
    d["left"] = int(c.traced.left);
    d["right"] = int(c.traced.right);
    d["length"] = c.length;
    d["max_surface_distance"] = c.max_surface_distance;
    d["on_staircase"] = c.on_staircase;
    d["edges_on_folds"] = c.edges_on_folds;
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_boundaries(py::module_& m) {
  m.def("smooth_boundaries", &boundaries_of, py::arg("painting"), py::arg("spacing"),
        py::arg("auto_spacing_edges"), py::arg("crease_angle_deg"), py::arg("painted_side"));
}

}  // namespace shotpaint::python
