// A force-feedback device in software, for users without one and for tests:
// a hand (mass, spring, damper) pulled towards a target that a scripted path,
// a replayed session or the mouse moves, and pushed back by the rendered
// force, as a real stylus is. Deterministic: each exchange() advances the
// simulation by exactly one tick, whatever the wall clock says.
#pragma once

#include <vector>

#include "shotpaint/haptics/device.h"
#include "shotpaint/haptics/triple_buffer.h"

namespace shotpaint::haptics {

struct HandModel {
  double mass_kg = 0.05;
  double stiffness_n_per_m = 200.0;  // how hard the hand pulls towards its target
  double damping_ns_per_m = 4.0;
};

// A point the hand aims at, from time t on (device frame, metres), with the
// buttons it holds there. Between waypoints the target moves linearly.
struct Waypoint {
  double t_s = 0.0;
  Vec3 position_m = Vec3::Zero();
  std::uint32_t buttons = 0;
};

struct SimulatedOptions {
  double tick_s = 1e-3;
  HandModel hand;
  // What a Falcon can do (FACTS.md), so the workflow feels the same.
  DeviceCapabilities capabilities{"simulated", true, 8.0, 3000.0, 20.0, 0.04, 4};
};

class SimulatedDevice : public HapticDevice {
 public:
  // Follows `path` (sorted by time, at least one waypoint) with the hand
  // model; after the last waypoint the target stays there. Throws
  // InvalidInputError for an empty or unsorted path or bad options.
  SimulatedDevice(std::vector<Waypoint> path, const SimulatedOptions& options = {});

  const DeviceCapabilities& capabilities() const override { return options_.capabilities; }
  // Tick-safe. Integrates the hand over one tick under `force_n`.
  DeviceState exchange(const Vec3& force_n) override;
  void close() noexcept override { closed_ = true; }

  // Mouse-driven mode: from any one thread, moves the target (and buttons)
  // from now on, overriding the path.
  void set_target(const Vec3& position_m, std::uint32_t buttons);
  double time_s() const { return t_; }
  // True once the last waypoint's time has passed.
  bool path_done() const { return t_ >= path_.back().t_s; }

 private:
  Waypoint target_at(double t);  // advances segment_

  std::vector<Waypoint> path_;
  SimulatedOptions options_;
  struct MouseTarget {
    bool set = false;
    Vec3 position_m = Vec3::Zero();
    std::uint32_t buttons = 0;
  };
  TripleBuffer<MouseTarget> mouse_;
  std::size_t segment_ = 0;  // path_[segment_] is the last waypoint passed
  double t_ = 0.0;
  Vec3 x_ = Vec3::Zero(), v_ = Vec3::Zero();
  bool closed_ = false;
};

}  // namespace shotpaint::haptics
