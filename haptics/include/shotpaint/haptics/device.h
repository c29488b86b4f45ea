// One interface for every device that moves the brush: force-feedback
// devices (simulated, Novint Falcon, OpenHaptics Touch) and input-only ones
// (SpaceMouse). The haptic loop calls exchange() once per tick.
#pragma once

#include <cstdint>
#include <string>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint::haptics {

// A device is absent or in use, stopped answering, or was unplugged.
class DeviceError : public Error {
 public:
  using Error::Error;
};

struct DeviceCapabilities {
  std::string name;          // "simulated", "Novint Falcon", ...
  bool force_output = true;  // false for input-only devices (SpaceMouse)
  double max_force_n = 0.0;  // forces are clamped to this before exchange()
  double max_stiffness_n_per_m = 0.0;
  double max_damping_ns_per_m = 0.0;
  double workspace_radius_m = 0.0;  // reach from the workspace centre
  int buttons = 0;
};

struct DeviceState {
  Vec3 position_m = Vec3::Zero();  // device frame, metres, workspace centre at 0
  Vec3 velocity_m_s = Vec3::Zero();
  std::uint32_t buttons = 0;  // bit k: button k held
  bool ready = true;          // homed / calibrated; no force is sent before
};

class HapticDevice {
 public:
  virtual ~HapticDevice() = default;
  virtual const DeviceCapabilities& capabilities() const = 0;
  // One round trip per haptic tick: sends `force_n` (device frame, newtons;
  // the loop has clamped it to max_force_n and made it finite) and returns
  // the device's new state. Must not allocate or wait beyond the device's
  // own latency. Throws DeviceError when the device stops answering.
  virtual DeviceState exchange(const Vec3& force_n) = 0;
  // Zero force, then release the device. Safe to call twice; never throws.
  virtual void close() noexcept = 0;
};

}  // namespace shotpaint::haptics
