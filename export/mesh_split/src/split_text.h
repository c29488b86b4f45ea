// How the mesh split's messages write numbers and points (plain, no CGAL).
#pragma once

#include <sstream>
#include <string>

#include "shotpaint/geometry/types.h"

namespace shotpaint {

inline std::string number(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// "(x, y, z)"
inline std::string text(const Vec3& p) {
  return "(" + number(p.x()) + ", " + number(p.y()) + ", " + number(p.z()) + ")";
}

}  // namespace shotpaint
