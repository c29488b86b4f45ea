// The kernel's basic types, shared by every library: points, triangles as
// vertex indices, the ids of the bisection forest, and materials.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

namespace shotpaint {

using Vec3 = Eigen::Vector3d;
using Tri = std::array<std::uint32_t, 3>;

using NodeId = std::uint32_t;                        // a node of the bisection forest
using VertexId = std::uint32_t;                      // a vertex of the bisection forest
inline constexpr std::uint32_t kNone = 0xFFFFFFFFu;  // no node (a border, no parent)

// A material id. 0 is the base material (painting with it erases); the
// others are paints.
using Material = std::uint8_t;
// How many materials there are: ids 0..15. The brush, the forest, the
// material tables, the stroke files and the splits all take these.
inline constexpr int kMaterialCount = 16;
// How many a painted 3MF carries: ids 0..14. PrusaSlicer's painting encoding
// gives material m extruder state m + 1, and its states end at 15.
inline constexpr int kMaterialsIn3mf = kMaterialCount - 1;

}  // namespace shotpaint
