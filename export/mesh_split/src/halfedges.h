// A directed edge of a triangle mesh as one map key (plain, no CGAL).
#pragma once

#include <cstdint>

namespace shotpaint {

// The halfedge from vertex `from` to vertex `to`; its twin is (to, from).
inline std::uint64_t directed_key(std::uint32_t from, std::uint32_t to) {
  return (static_cast<std::uint64_t>(from) << 32) | to;
}

}  // namespace shotpaint
