// Between the device's frame (metres about its workspace centre) and the
// model's (model units): a uniform scale and an offset, and a zoom that, as
// in the point-painting paper (4.1), scales hand motion down and force up so
// that fine work keeps the same feel.
#pragma once

#include <cmath>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint::haptics {

struct WorkspaceMapping {
  Vec3 centre = Vec3::Zero();       // the model point at the device's workspace centre
  double units_per_metre = 1000.0;  // model units the hand covers per metre at zoom 1
  double zoom = 1.0;                // > 1: motion scaled down by zoom, stiffness up by zoom

  double scale() const { return units_per_metre / zoom; }  // model units per device metre
  Vec3 to_model(const Vec3& device_m) const { return centre + scale() * device_m; }
  Vec3 to_device(const Vec3& model) const { return (model - centre) / scale(); }
  Vec3 velocity_to_model(const Vec3& v_m_s) const { return scale() * v_m_s; }
  // A device's stiffness (N/m) as felt on the model: N per model unit.
  double stiffness_per_unit(double n_per_m) const { return n_per_m / scale(); }
  double damping_per_unit(double ns_per_m) const { return ns_per_m / scale(); }

  // Throws InvalidInputError unless scale and zoom are positive and finite.
  void validate() const {
    if (!(units_per_metre > 0.0) || !std::isfinite(units_per_metre) || !(zoom > 0.0) ||
        !std::isfinite(zoom) || !centre.allFinite()) {
      throw InvalidInputError("workspace mapping: scale and zoom must be positive and finite");
    }
  }
};

// The mapping that fits `box` (the model's bounds) into a workspace of
// radius `workspace_radius_m`, centred on the box, at zoom 1.
inline WorkspaceMapping fit_workspace(const Box3& box, double workspace_radius_m) {
  WorkspaceMapping m;
  m.centre = 0.5 * (box.min + box.max);
  const double half = 0.5 * box.diagonal();
  m.units_per_metre = half > 0.0 && workspace_radius_m > 0.0 ? half / workspace_radius_m : 1000.0;
  return m;
}

}  // namespace shotpaint::haptics
