#include "shotpaint/export/cad/section_loft.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepOffsetAPI_ThruSections.hxx>
#include <Standard_Failure.hxx>
#include <algorithm>
#include <cmath>
#include <gp_Ax2.hxx>
#include <gp_Elips.hxx>

#include "occt_part.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

void check(const std::vector<EllipticalSection>& sections, const std::string& name) {
  if (sections.size() < 2) {
    throw InvalidInputError(name + ": a loft needs two sections or more, got " +
                            std::to_string(sections.size()));
  }
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const EllipticalSection& s = sections[i];
    const std::string where = name + ": section " + std::to_string(i);
    if (!(s.half_width > 0.0) || !std::isfinite(s.half_width) || !(s.half_height > 0.0) ||
        !std::isfinite(s.half_height)) {
      throw InvalidInputError(where + ": its half-axes must be positive numbers");
    }
    if (!std::isfinite(s.x) || !std::isfinite(s.lift)) {
      throw InvalidInputError(where + ": its place is not finite");
    }
    if (i > 0 && !(s.x > sections[i - 1].x)) {
      throw InvalidInputError(where + ": x must increase from section to section");
    }
  }
}

}  // namespace

BrepPart loft_elliptical_sections(const std::vector<EllipticalSection>& sections,
                                  const std::string& name) {
  check(sections, name);
  try {
    BRepOffsetAPI_ThruSections loft(/*isSolid=*/true, /*ruled=*/false, 1e-6);
    for (const EllipticalSection& s : sections) {
      // gp_Elips wants its major radius on the frame's x direction; the
      // frame's normal is the loft's axis.
      const bool wide = s.half_width >= s.half_height;
      const gp_Ax2 frame(gp_Pnt(s.x, 0.0, s.lift), gp::DX(), wide ? gp::DY() : gp::DZ());
      const gp_Elips ellipse(frame, std::max(s.half_width, s.half_height),
                             std::min(s.half_width, s.half_height));
      loft.AddWire(BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(ellipse)).Wire());
    }
    loft.CheckCompatibility(false);
    loft.Build();
    if (!loft.IsDone()) throw TopologyError(name + ": the loft failed");
    return make_part(loft.Shape());
  } catch (const Standard_Failure& e) {
    throw TopologyError(name + ": the loft failed: " + e.GetMessageString());
  }
}

}  // namespace shotpaint
