// The bundled default CAD part: a toothbrush-like handle (mesh-painting paper,
// Fig. 18), built in code as exact B-rep geometry. Its grip is where the
// bundled stroke session paints the second material.
#pragma once

#include <vector>

#include "shotpaint/export/cad/brep_part.h"
#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/painted_mesh.h"
#include "shotpaint/geometry/paint/stroke.h"

namespace shotpaint {

struct ToothbrushOptions {
  double length_mm = 190.0;  // from the butt end (x = 0) to the head's tip
  double scale = 1.0;        // multiplies the cross-sections' sizes
};

// One closed, valid solid: elliptical cross-sections lofted smoothly along x
// (butt, grip, neck, head), flat at both ends, its top facing +z. The grip's
// widest section is at x = 0.37 * length. Throws InvalidInputError for a
// length or scale that is not a positive finite number.
BrepPart make_toothbrush_part(const ToothbrushOptions& options = {});

// x of the grip's middle for those options.
double toothbrush_grip_x(const ToothbrushOptions& options = {});

// The demo's materials: 0 "PP substrate", 1 "TPE grip", 2 "TPE soft-touch".
MaterialTable toothbrush_materials();

// The demo's bundled stroke session on a tessellation of the default
// toothbrush (`painted`): a thumb pad along the top of the grip (material 1)
// and a finger rest under it (material 2), every sample on the surface.
std::vector<Stroke> toothbrush_grip_strokes(const PaintedMesh& painted);

}  // namespace shotpaint
