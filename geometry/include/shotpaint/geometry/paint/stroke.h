// What the brush is moved through: samples of the tool (position, radius,
// material, optionally the force direction) and strokes made of them. Files
// of them: io/stroke_file.h.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "shotpaint/geometry/types.h"

namespace shotpaint {

struct StrokeSample {
  double t = 0.0;
  Vec3 position = Vec3::Zero();
  double radius = 0.0;
  Material material = 0;
  std::optional<Vec3> force_direction;  // unit length when present
  std::size_t line = 0;                 // line it was read from (0: not from a file), for messages
};

struct Stroke {
  long id = 0;
  std::vector<StrokeSample> samples;
};

}  // namespace shotpaint
