#include "split_reports.h"

#include "shotpaint/geometry/errors.h"

namespace py = pybind11;

namespace shotpaint::python {

py::dict to_dict(const SplitReport& report) {
  py::list bodies;
  for (const BodyReport& b : report.bodies) {
    py::dict d;
    d["name"] = b.name;
    d["material"] = b.material;
    d["material_id"] = int(b.material_id);
    d["volume"] = b.volume;
    d["valid"] = b.valid;
    d["closed"] = b.closed;
    bodies.append(d);
  }
  py::dict out;
  out["bodies"] = bodies;
  out["input_volume"] = report.input_volume;
  out["volume_sum_error"] = report.volume_sum_error;
  out["overlap_volume"] = report.overlap_volume;
  return out;
}

SplitOptions split_options_of(const std::string& mode, double thickness,
                              const std::vector<double>& direction, const std::string& surface) {
  SplitOptions o;
  o.mode = parse_split_mode(mode, "mode");
  o.surface = parse_cut_surface(surface, "surface");
  check_thickness(thickness, "thickness");
  o.thickness = thickness;
  if (!direction.empty()) {
    if (direction.size() != 3) throw InvalidInputError("direction: give three numbers x, y, z");
    o.direction = user_direction(Vec3(direction[0], direction[1], direction[2]), "direction");
  }
  return o;
}

}  // namespace shotpaint::python
