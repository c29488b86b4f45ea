#include "shotpaint/haptics/simulated_device.h"

#include <cmath>
#include <string>

namespace shotpaint::haptics {
namespace {

bool positive(double x) { return x > 0.0 && std::isfinite(x); }

}  // namespace

SimulatedDevice::SimulatedDevice(std::vector<Waypoint> path, const SimulatedOptions& options)
    : path_(std::move(path)), options_(options) {
  if (path_.empty()) throw InvalidInputError("simulated device: the path has no waypoints");
  for (std::size_t i = 0; i < path_.size(); ++i) {
    if (!std::isfinite(path_[i].t_s) || !path_[i].position_m.allFinite()) {
      throw InvalidInputError("simulated device: waypoint " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && path_[i].t_s < path_[i - 1].t_s) {
      throw InvalidInputError("simulated device: waypoint " + std::to_string(i) +
                              " comes before the one ahead of it");
    }
  }
  const HandModel& h = options_.hand;
  if (!positive(options_.tick_s) || !positive(h.mass_kg) || !positive(h.stiffness_n_per_m) ||
      !(h.damping_ns_per_m >= 0.0) || !std::isfinite(h.damping_ns_per_m)) {
    throw InvalidInputError(
        "simulated device: the tick, the hand's mass and stiffness must be "
        "positive, its damping non-negative");
  }
  x_ = path_.front().position_m;
}

Waypoint SimulatedDevice::target_at(double t) {
  while (segment_ + 1 < path_.size() && path_[segment_ + 1].t_s <= t) ++segment_;
  const Waypoint& a = path_[segment_];
  if (segment_ + 1 == path_.size() || t <= a.t_s) return {t, a.position_m, a.buttons};
  const Waypoint& b = path_[segment_ + 1];
  const double w = (t - a.t_s) / (b.t_s - a.t_s);
  return {t, a.position_m + w * (b.position_m - a.position_m), a.buttons};
}

DeviceState SimulatedDevice::exchange(const Vec3& force_n) {
  if (closed_) throw DeviceError("the simulated device was closed");
  t_ += options_.tick_s;
  Waypoint target = target_at(t_);
  const MouseTarget& mouse = mouse_.read();
  if (mouse.set) target = {t_, mouse.position_m, mouse.buttons};
  // Semi-implicit Euler: stable for the wall stiffnesses a device renders
  // (3000 N/m on 50 g: omega * dt = 0.25 at 1 kHz).
  const HandModel& h = options_.hand;
  const Vec3 f = force_n.allFinite() ? force_n : Vec3::Zero();
  const Vec3 pull = h.stiffness_n_per_m * (target.position_m - x_) - h.damping_ns_per_m * v_;
  v_ += options_.tick_s * (pull + f) / h.mass_kg;
  x_ += options_.tick_s * v_;
  DeviceState s;
  s.position_m = x_;
  s.velocity_m_s = v_;
  s.buttons = target.buttons;
  s.ready = true;
  return s;
}

void SimulatedDevice::set_target(const Vec3& position_m, std::uint32_t buttons) {
  mouse_.write({true, position_m, buttons});
}

}  // namespace shotpaint::haptics
