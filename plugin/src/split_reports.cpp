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

SplitMode split_mode_of(const std::string& text) {
  if (text == "skin") return SplitMode::kSkin;
  if (text == "cut") return SplitMode::kCut;
  throw InvalidInputError("mode: \"" + text + "\" is neither skin nor cut");
}

Vec3 split_direction_of(const std::vector<double>& xyz) {
  if (xyz.empty()) return Vec3::Zero();
  if (xyz.size() != 3) throw InvalidInputError("direction: give three numbers x, y, z");
  const Vec3 d(xyz[0], xyz[1], xyz[2]);
  if (!d.allFinite() || !(d.norm() > 0.0)) throw InvalidInputError("direction: not a direction");
  return d.normalized();
}

}  // namespace shotpaint::python
