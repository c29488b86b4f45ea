// A triangulated surface spanning a closed loop of points (CGAL's hole
// filling, in its own translation unit, with an inexact kernel: the patch is
// made, not decided on; the Booleans' checks stay exact).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

struct SpanPatch {
  // Vertex k < loop size is loop point k; vertex k >= it is inner[k - size].
  std::vector<Vec3> inner;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// The surface bounded by the closed `loop` (its points in order, the last
// joined to the first): the triangulation of least area and dihedral angles
// over the loop's own points (Liepa's hole filling), refined until its
// triangles are of the loop's edge lengths, and (`fair`) faired as a
// membrane with the loop held, so it spans the loop smoothly. (Fairing's
// cotangent weights can push it past a loop that turns sharply, round a
// part's edges; unfaired, the refined patch stays where its triangulation is.) `outside`, when given, holds
// per loop edge (i, i + 1) a point off it, outside the part: the filling
// weighs its triangles' angles against the triangle edge-to-point, so it
// leaves the loop straight into the part instead of lying along the
// surface where the loop runs on a flat face. Orientation: arbitrary.
// Nothing when no triangulation exists (a loop folding onto itself).
std::optional<SpanPatch> span_loop(const std::vector<Vec3>& loop,
                                   const std::vector<Vec3>& outside = {}, bool fair = true);

}  // namespace shotpaint
