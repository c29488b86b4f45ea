// The toothbrush is a smooth loft (BRepOffsetAPI_ThruSections) through
// elliptical wires: one B-spline side face closed round its seam, and two
// planar end faces.
#include "toothbrush.h"

#include <cmath>
#include <string>

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepOffsetAPI_ThruSections.hxx>
#include <Standard_Failure.hxx>
#include <gp_Ax2.hxx>
#include <gp_Elips.hxx>

#include "occt_part.h"
#include "shotpaint/geometry/errors.h"

namespace shotpaint {
namespace {

// Stations along the handle, as fractions of the length: half-width (y),
// half-height (z) and the height of the section's centre, in mm at scale 1.
struct Station {
  double at, half_width, half_height, lift;
};
constexpr Station kStations[] = {
    {0.00, 6.0, 4.5, 0.0},   // butt end
    {0.16, 8.0, 6.0, 0.6},   //
    {0.37, 9.5, 7.0, 1.6},   // the grip
    {0.58, 7.0, 5.0, 1.2},   //
    {0.79, 3.8, 3.0, 0.0},   // neck
    {0.92, 5.5, 3.2, -0.6},  // head
    {1.00, 5.0, 3.0, -0.6},  // tip
};
constexpr double kGripAt = 0.37;

void check(const ToothbrushOptions& o) {
  if (!(o.length_mm > 0.0) || !std::isfinite(o.length_mm)) {
    throw InvalidInputError("toothbrush: the length must be a positive number, got " +
                            std::to_string(o.length_mm));
  }
  if (!(o.scale > 0.0) || !std::isfinite(o.scale)) {
    throw InvalidInputError("toothbrush: the scale must be a positive number, got " +
                            std::to_string(o.scale));
  }
}

}  // namespace

double toothbrush_grip_x(const ToothbrushOptions& options) {
  check(options);
  return kGripAt * options.length_mm;
}

BrepPart make_toothbrush_part(const ToothbrushOptions& options) {
  check(options);
  try {
    BRepOffsetAPI_ThruSections loft(/*isSolid=*/true, /*ruled=*/false, 1e-6);
    for (const Station& s : kStations) {
      const double w = s.half_width * options.scale, h = s.half_height * options.scale;
      // gp_Elips wants its major radius on the frame's x direction: the
      // section's width, along y; the frame's normal is the handle's axis.
      const gp_Ax2 frame(gp_Pnt(s.at * options.length_mm, 0.0, s.lift * options.scale), gp::DX(),
                         gp::DY());
      const gp_Elips ellipse(frame, std::max(w, h), std::min(w, h));
      loft.AddWire(BRepBuilderAPI_MakeWire(BRepBuilderAPI_MakeEdge(ellipse)).Wire());
    }
    loft.CheckCompatibility(false);
    loft.Build();
    if (!loft.IsDone()) throw TopologyError("toothbrush: the loft failed");
    return make_part(loft.Shape());
  } catch (const Standard_Failure& e) {
    throw TopologyError(std::string("toothbrush: the loft failed: ") + e.GetMessageString());
  }
}

}  // namespace shotpaint
