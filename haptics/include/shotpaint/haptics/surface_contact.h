// The haptic loop's tick on a model: the device point mapped into the model
// (WorkspaceMapping), the proxy renderer's force for it, and the contact
// reported for the display and the paint loop.
#pragma once

#include "shotpaint/haptics/haptic_loop.h"
#include "shotpaint/haptics/proxy_renderer.h"
#include "shotpaint/haptics/workspace_mapping.h"

namespace shotpaint::haptics {

class SurfaceContact : public TickModel {
 public:
  // Borrows both; they must outlive it. The mapping has no rotation, so the
  // renderer's force (model axes) is the device's force.
  SurfaceContact(ProxyRenderer& renderer, const WorkspaceMapping& mapping)
      : renderer_(renderer), mapping_(mapping) {}

  Vec3 tick(const DeviceState& state, double dt_s, ContactEvent& event) override {
    const Vec3 point = mapping_.to_model(state.position_m);
    const ProxyResult r =
        renderer_.step(point, mapping_.velocity_to_model(state.velocity_m_s), dt_s);
    event.device_model = point;
    event.contact = r.contact;
    event.tool = r.contact ? r.surface_point : r.proxy;
    event.normal = r.normal;
    event.triangle = r.triangle;
    return r.force;
  }

 private:
  ProxyRenderer& renderer_;
  WorkspaceMapping mapping_;
};

}  // namespace shotpaint::haptics
