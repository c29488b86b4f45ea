// A small deterministic random source shared by the haptics tests.
#pragma once

#include <cmath>
#include <cstdint>

#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint::test {

// Pseudo-random numbers in [0, 1), the same on every run.
struct Lcg {
  std::uint64_t state;
  double operator()() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) / double(1ull << 53);
  }
  Vec3 unit() {
    const double z = 2.0 * (*this)() - 1.0, a = 2.0 * M_PI * (*this)();
    const double s = std::sqrt(1.0 - z * z);
    return Vec3(s * std::cos(a), s * std::sin(a), z);
  }
};

}  // namespace shotpaint::test
