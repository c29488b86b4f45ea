// Tessellating a B-rep part into one closed triangle mesh that the painting
// kernel can use, where every triangle remembers the B-rep face it came from
// and the face parameters (u, v) of its corners. Paint and curves found on the
// mesh then map back onto the exact surfaces.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "shotpaint/export/cad/brep_part.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

using Vec2 = Eigen::Vector2d;

struct TessellationOptions {
  // Largest distance between a triangle and its face, in model units; 0 picks
  // 0.1% of the part's bounding-box diagonal.
  double linear_deflection = 0.0;
  // Largest angle between the normals of neighbouring triangles on one face,
  // in radians.
  double angular_deflection = 0.35;
};

struct TessellatedPart {
  TriangleMesh mesh;                   // welded along face borders: closed where the part is
  std::vector<std::uint32_t> face_of;  // per triangle: 0-based face index of the part
  std::vector<std::array<Vec2, 3>> corner_uv;  // per triangle: (u, v) of its corners on that face
  double linear_deflection = 0.0;              // the value used
};

// Meshes every face of the part (BRepMesh) and welds the faces' meshes along
// their shared edges, outward facing. Throws InvalidInputError for a
// deflection that is negative, NaN or infinite, or a part with no faces;
// TopologyError when a face cannot be meshed (naming the face).
TessellatedPart tessellate(const BrepPart& part, const TessellationOptions& options = {});

// A point on the tessellation (triangle, barycentric weights) as the face it
// belongs to and its exact (u, v) there: the interpolated corners' (u, v)
// refined by projecting the point onto the face's surface.
struct FacePoint {
  std::uint32_t face = 0;
  Vec2 uv = Vec2::Zero();
  Vec3 point = Vec3::Zero();  // on the exact surface
};
FacePoint to_face_point(const BrepPart& part, const TessellatedPart& mesh, std::uint32_t triangle,
                        const Vec3& barycentric);

}  // namespace shotpaint
