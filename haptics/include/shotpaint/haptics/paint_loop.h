// The paint side of the haptic loop, run at about 30 Hz on another thread:
// it drains the contact events the force loop queued, and while the stylus
// touches the surface with its paint button held, paints the sphere tool at
// the contact point into the kernel, stroke by stroke. It is the only side
// that takes time (subdivision), and it never holds up the force loop.
#pragma once

#include <cstdint>
#include <vector>

#include "shotpaint/geometry/paint/painted_mesh.h"
#include "shotpaint/haptics/haptic_loop.h"
#include "shotpaint/haptics/loop_timing.h"

namespace shotpaint::haptics {

struct PaintLoopOptions {
  double radius = 1.0;  // of the sphere tool, model units
  Material material = 1;
  // A new sample once the contact has moved this fraction of the radius
  // from the last one painted (denser samples paint the same, slower).
  double spacing_fraction = 0.25;
  // Buttons that paint (any of them held); 0: paint whenever in contact.
  std::uint32_t paint_buttons = 1;
};

// A painted sample as the session records it: the stroke sample, and the
// force and buttons of the tick it came from.
struct PaintedSample {
  long stroke = 0;
  StrokeSample sample;
  Vec3 force_n = Vec3::Zero();
  std::uint32_t buttons = 0;
};

class PaintLoop {
 public:
  // Throws InvalidInputError for a radius or spacing that is not positive
  // and finite, or a material outside 1..15.
  PaintLoop(PaintedMesh& mesh, const PaintLoopOptions& options);

  // Drains `contacts` (the consumer side) and paints. Returns how many
  // samples it painted.
  std::size_t step(SpscRing<ContactEvent, HapticLoop::kContactCapacity>& contacts);
  // Paints one event (step() calls it for each): for tests and replays.
  bool apply(const ContactEvent& event);
  // Ends the open stroke, if any, and settles the mesh.
  void finish();

  const std::vector<PaintedSample>& painted() const { return painted_; }
  std::size_t strokes() const { return std::size_t(next_stroke_); }
  // Microseconds from each painted sample's tick to its paint being in the
  // kernel (the tick's clock_ns against the clock after add_sample).
  Percentiles latency_us() const { return percentiles_of(latency_us_); }

 private:
  PaintedMesh& mesh_;
  PaintLoopOptions options_;
  bool stroke_open_ = false;
  long next_stroke_ = 0;
  Vec3 last_painted_ = Vec3::Zero();
  std::vector<PaintedSample> painted_;
  std::vector<double> latency_us_;
};

}  // namespace shotpaint::haptics
