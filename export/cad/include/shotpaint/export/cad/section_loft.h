// A solid lofted smoothly through elliptical cross-sections along x, as
// handles and grips are modelled (the bundled toothbrush is one): one
// B-spline side face closed round its seam, and two planar end faces.
#pragma once

#include <string>
#include <vector>

#include "shotpaint/export/cad/brep_part.h"

namespace shotpaint {

// A section in the plane x = `x`, centred at (x, 0, lift), with half-axes
// `half_width` along y and `half_height` along z.
struct EllipticalSection {
  double x = 0.0;
  double half_width = 0.0;
  double half_height = 0.0;
  double lift = 0.0;
};

// One closed, valid solid through the sections, in order. Throws
// InvalidInputError "<name>: ..." for fewer than two sections, x not
// increasing, or a size that is not a positive finite number (a lift that
// is not finite); TopologyError "<name>: the loft failed" when OCCT fails.
BrepPart loft_elliptical_sections(const std::vector<EllipticalSection>& sections,
                                  const std::string& name);

}  // namespace shotpaint
