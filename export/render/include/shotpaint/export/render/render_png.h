// Pictures (PNG) of painted parts and split bodies, for reports: the meshes
// are written as a POV-Ray scene and rendered by the `povray` program.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

// 8-bit sRGB (brep_part.h has its own Rgb, in [0, 1]).
using Rgb8 = std::array<std::uint8_t, 3>;

// One mesh of a picture: a colour per triangle (face_rgb, same length as
// mesh.triangles) or, when face_rgb is empty, one colour for all of it.
// `offset` moves the mesh for an exploded view.
struct RenderMesh {
  TriangleMesh mesh;
  Rgb8 rgb{200, 200, 200};
  std::vector<Rgb8> face_rgb;
  Vec3 offset = Vec3::Zero();
};

struct RenderOptions {
  int width = 1200, height = 800;  // pixels, each 16..8192
  // From where the camera looks at the scene's centre (any length), and
  // which way is up on the picture; the camera frames every mesh.
  Vec3 view_direction = Vec3(-1.0, -1.6, 1.1);
  Vec3 up = Vec3::UnitZ();
  Rgb8 background{255, 255, 255};
  bool antialias = true;
  // Smooth shading that keeps sharp edges: edges whose triangles meet at more
  // than this angle (degrees, 0..180) stay sharp, the rest shade smooth, and
  // the parts then cast shadows on the floor only. 0 shades every triangle flat.
  double crease_angle_deg = 35.0;
};

// True when the `povray` program can be found on PATH.
bool renderer_available();

// Renders `meshes` into `png` (written atomically). Throws InvalidInputError
// for bad options or no triangles at all, IoError when povray is missing,
// fails, or its picture cannot be written; the message names the cause
// (povray's own last error line included).
void render_png(const std::vector<RenderMesh>& meshes, const std::filesystem::path& png,
                const RenderOptions& options = {});

}  // namespace shotpaint
