// The bundled default CAD part: a toothbrush-like handle (mesh-painting paper,
// Fig. 18), built in code as exact B-rep geometry. Its grip is where the
// bundled stroke session paints the second material.
#pragma once

#include "brep_part.h"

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

}  // namespace shotpaint
