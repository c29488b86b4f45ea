// The solid a skin is cut with (plain geometry, no CGAL): a painted patch,
// a copy of it moved inward by the thickness, and walls along its border.
// Intersecting the part with it leaves the skin under the patch.
#pragma once

#include <cstdint>
#include <vector>

#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

// Per vertex of `triangles` (zero for others), the displacement that moves
// the surface there a unit distance inward. Each base triangle's corners
// (`base_of`, one per triangle; any other size: every triangle is its own
// base) get either (`mitred`) the least-squares fit to their own faces'
// planes (the normal where flat, the mitre at a crease, so faces keep their
// distance) or the mean normal of the surface within `radius` (smooth where a
// fine mesh bends sharply, but thinner across a crease). Inside a base
// triangle the corners' displacements are interpolated linearly: the offset
// is affine on each flat base triangle, so the slivers a repaint leaves there
// cannot fold.
std::vector<Vec3> skin_offsets(const TriangleMesh& mesh, const std::vector<std::uint32_t>& base_of,
                               const std::vector<std::uint32_t>& triangles, double radius,
                               bool mitred);

// Splits `triangles` (indices into mesh.triangles) into edge-connected
// patches, each listed in ascending order, patches ordered by first triangle.
std::vector<std::vector<std::uint32_t>> patch_components(
    const TriangleMesh& mesh, const std::vector<std::uint32_t>& triangles);

// The closed, outward tool for the patch `triangles` of the closed mesh
// `part`: the patch moved out by `outward` times `directions` (so the part's
// own surface bounds the intersection), its copy moved in by `inward` times
// them (reversed), and walls joining them through the patch border itself.
// A border shared by two patches gets the same wall triangles in both, so
// neighbouring tools meet face to face. Precondition: inward > 0, outward >= 0.
TriangleMesh build_skin_tool(const TriangleMesh& part, const std::vector<Vec3>& directions,
                             const std::vector<std::uint32_t>& triangles, double inward,
                             double outward);

}  // namespace shotpaint
