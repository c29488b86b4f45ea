// What a split into bodies reports, whichever route made it (B-rep or mesh):
// the checks the issue asks for, per body and for the whole.
#pragma once

#include <string>
#include <vector>

#include "shotpaint/geometry/types.h"

namespace shotpaint {

struct BodyReport {
  std::string name;
  std::string material;  // the material's name
  Material material_id = 0;
  double volume = 0.0;  // cubic model units
  bool valid = false;   // B-rep: BRepCheck_Analyzer; mesh: no self-intersection
  bool closed = false;  // bounds a volume
};

// Skin mode: the thickness measured along inward rays from the painted
// faces to the skin's inner face (side walls at the border left out).
struct SkinThickness {
  std::string material;
  std::size_t samples = 0;
  double min = 0.0, median = 0.0, max = 0.0;
};

struct SplitReport {
  std::vector<BodyReport> bodies;
  double input_volume = 0.0;
  // |sum of the bodies' volumes - input volume| / input volume.
  double volume_sum_error = 0.0;
  // Sum of the volumes every pair of bodies shares (ideally 0).
  double overlap_volume = 0.0;
};

}  // namespace shotpaint
