// Writing traced and smoothed boundary curves: the JSON the `boundary` command
// prints, and OBJ polylines ("l" records) for any viewer.
#pragma once

#include <filesystem>
#include <vector>

#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

struct ExportCurve {
  std::vector<Vec3> points;  // closed curves do not repeat the first point
  bool closed = false;
  Material left = 0;
  Material right = 0;
  double max_surface_distance = 0.0;
  double max_raw_distance = 0.0;
};

// Length of the polyline (closing segment included when closed).
double curve_length(const ExportCurve& curve);

// {"curves": [{"points", "closed", "materials": [left, right], "length",
//   "max_surface_distance", "max_raw_distance"}, ...]}. Written atomically.
// Both writers throw InvalidInputError for a non-finite coordinate and IoError
// when the file cannot be written; nothing is left behind.
void write_curves_json(const std::filesystem::path& path, const std::vector<ExportCurve>& curves);
// One object per curve, named by its materials; closed curves end with their first vertex.
// Every curve needs at least 2 points (InvalidInputError otherwise).
void write_curves_obj(const std::filesystem::path& path, const std::vector<ExportCurve>& curves);

}  // namespace shotpaint
