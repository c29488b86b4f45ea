#include "shotpaint/haptics/paint_loop.h"

#include <cmath>

namespace shotpaint::haptics {

PaintLoop::PaintLoop(PaintedMesh& mesh, const PaintLoopOptions& options)
    : mesh_(mesh), options_(options) {
  if (!(options.radius > 0.0) || !std::isfinite(options.radius) ||
      !(options.spacing_fraction > 0.0) || !std::isfinite(options.spacing_fraction)) {
    throw InvalidInputError("paint loop: the radius and the sample spacing must be positive");
  }
  if (options.material == 0 || options.material >= kMaterialCount) {
    throw InvalidInputError("paint loop: material " + std::to_string(options.material) +
                            " is not a paint (1.." + std::to_string(kMaterialCount - 1) + ")");
  }
}

bool PaintLoop::apply(const ContactEvent& e) {
  // An undo on the painting's own thread closes (and takes back) the stroke
  // under way: painting goes on as a new stroke.
  if (stroke_open_ && !mesh_.stroke_open()) stroke_open_ = false;
  const bool pressed = options_.paint_buttons == 0 || (e.buttons & options_.paint_buttons) != 0;
  if (!(e.contact && pressed)) {
    if (stroke_open_) {
      mesh_.end_stroke();
      stroke_open_ = false;
    }
    return false;
  }
  const double spacing = options_.spacing_fraction * options_.radius;
  if (stroke_open_ && (e.tool - last_painted_).norm() < spacing) return false;
  if (!stroke_open_) {
    mesh_.begin_stroke();
    stroke_open_ = true;
    ++next_stroke_;
  }
  PaintedSample p;
  p.stroke = next_stroke_ - 1;
  p.sample.t = e.t_s;
  p.sample.position = e.tool;
  p.sample.radius = options_.radius;
  p.sample.material = options_.material;
  p.force_n = e.force_n;
  p.buttons = e.buttons;
  mesh_.add_sample(p.sample);
  if (e.clock_ns != 0) latency_us_.push_back(double(monotonic_ns() - e.clock_ns) * 1e-3);
  painted_.push_back(p);
  last_painted_ = e.tool;
  return true;
}

std::size_t PaintLoop::step(SpscRing<ContactEvent, HapticLoop::kContactCapacity>& contacts) {
  std::size_t count = 0;
  ContactEvent e;
  while (contacts.try_pop(e)) count += apply(e) ? 1 : 0;
  return count;
}

void PaintLoop::finish() {
  if (stroke_open_) mesh_.end_stroke();
  stroke_open_ = false;
  mesh_.settle();
}

}  // namespace shotpaint::haptics
