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

}  // namespace shotpaint::python
