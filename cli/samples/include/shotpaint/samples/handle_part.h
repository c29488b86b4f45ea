// The bundled default: a handle-like part generated in code, with few and
// large triangles, and a stroke session that paints fine detail on it (the
// paper's Fig. 8: an "S" inside one original triangle, plus a grip band).
#pragma once

#include <vector>

#include "shotpaint/geometry/paint/stroke.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

struct HandlePartOptions {
  double length_mm = 120.0;
  double width_mm = 24.0;
  double height_mm = 16.0;
  int segments_along = 6;  // few segments: large triangles
  int segments_around = 8;
};

// A closed, outward-oriented, manifold handle (a rounded bar with tapered
// ends), centred on the origin with its length along x.
TriangleMesh make_handle_part(const HandlePartOptions& options = {});

// The bundled stroke session for make_handle_part(): an "S" in material 1 lying
// inside one original triangle of the top face, and a grip band in material 2.
// Every sample lies on the surface.
std::vector<Stroke> make_default_strokes(const TriangleMesh& part);

}  // namespace shotpaint
