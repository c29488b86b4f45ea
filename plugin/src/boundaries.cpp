// The boundaries between painted regions as smooth curves lying on the part
// (trace, key points, centripetal Catmull-Rom, projection onto the surface),
// and the painting repainted to them.
#include <pybind11/stl.h>

#include "arrays.h"
#include "bindings.h"
#include "shotpaint/geometry/boundary/curve_repaint.h"
#include "shotpaint/geometry/boundary/painting_boundaries.h"
#include "shotpaint/geometry/errors.h"

namespace py = pybind11;

namespace shotpaint::python {
namespace {

PaintedSide side_of(const std::string& text) {
  if (text == "left") return PaintedSide::kLeft;
  if (text == "right") return PaintedSide::kRight;
  if (text == "unknown") return PaintedSide::kUnknown;
  throw InvalidInputError("painted_side: \"" + text + "\" is none of left, right, unknown");
}

// corner_angle_deg 0: the painting as it is (no corner filter).
PaintingBoundaryOptions options_of(double spacing, double auto_spacing_edges,
                                   double crease_angle_deg, const std::string& painted_side,
                                   double corner_angle_deg) {
  PaintingBoundaryOptions o;
  o.filter_corners = corner_angle_deg != 0.0;
  o.corners.threshold_degrees = corner_angle_deg;
  o.curves.spacing = spacing;
  o.curves.auto_spacing_edges = auto_spacing_edges;
  o.curves.crease_angle_deg = crease_angle_deg;
  o.curves.painted_side = side_of(painted_side);
  return o;
}

py::list boundaries_of(PaintedMesh& mesh, double spacing, double auto_spacing_edges,
                       double crease_angle_deg, const std::string& painted_side,
                       double corner_angle_deg) {
  const PaintingBoundaryOptions o =
      options_of(spacing, auto_spacing_edges, crease_angle_deg, painted_side, corner_angle_deg);
  std::vector<SmoothBoundary> curves;
  {
    py::gil_scoped_release unlocked;
    curves = smooth_painting_boundaries(mesh, o).curves;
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

// The leaf mesh cut along the smooth curves, each piece in the material on
// its side: the painted regions bounded by the curves instead of the
// staircase. The painting itself is not changed.
py::dict repainted(PaintedMesh& mesh, double spacing, double auto_spacing_edges,
                   double crease_angle_deg, const std::string& painted_side,
                   double corner_angle_deg) {
  const PaintingBoundaryOptions o =
      options_of(spacing, auto_spacing_edges, crease_angle_deg, painted_side, corner_angle_deg);
  RepaintResult r;
  std::size_t curve_count = 0;
  {
    py::gil_scoped_release unlocked;
    const PaintingBoundaries b = smooth_painting_boundaries(mesh, o);
    curve_count = b.curves.size();
    r = repaint_to_curves(b.leaves, b.curves);
  }
  py::dict d;
  d["points"] = to_array(r.mesh.mesh.positions);
  d["triangles"] = to_array(r.mesh.mesh.triangles);
  d["materials"] = to_array(r.mesh.materials);
  d["base_of"] = to_array(r.mesh.base_of);
  d["cut_triangles"] = r.cut_triangles;
  d["curves"] = curve_count;
  return d;
}

}  // namespace

void bind_boundaries(py::module_& m) {
  m.def("smooth_boundaries", &boundaries_of, py::arg("painting"), py::arg("spacing"),
        py::arg("auto_spacing_edges"), py::arg("crease_angle_deg"), py::arg("painted_side"),
        py::arg("corner_angle_deg"));
  m.def("repaint_to_curves", &repainted, py::arg("painting"), py::arg("spacing"),
        py::arg("auto_spacing_edges"), py::arg("crease_angle_deg"), py::arg("painted_side"),
        py::arg("corner_angle_deg"));
}

}  // namespace shotpaint::python
