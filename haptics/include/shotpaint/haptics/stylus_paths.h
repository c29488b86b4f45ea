// Paths for the simulated device's hand: a scripted stroke over a model, or
// the replay of a recorded session. The hand aims `press_depth` (model
// units) below the surface where it paints, so it presses against the
// rendered wall as a user does, and lifts between strokes.
#pragma once

#include <vector>

#include "shotpaint/geometry/paint/stroke.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"
#include "shotpaint/haptics/simulated_device.h"
#include "shotpaint/haptics/workspace_mapping.h"

namespace shotpaint::haptics {

struct StylusPathOptions {
  double press_depth = 1.0;  // model units below the surface while painting
  double lift_height = 5.0;  // model units above it between strokes
  double approach_s = 0.3;   // to come down onto the surface, and to lift off
  // Held at a stroke's last point before lifting, so that the hand, which
  // lags its target, gets there too.
  double dwell_s = 0.15;
  double pass_s = 2.0;  // stroke_across_top: one pass across the model this long
  std::uint32_t paint_buttons = 1;
};

// One stroke over the top of the model (largest z), along x through the
// middle in y, from 10% to 90% of the bounds and back, a pass every
// pass_s, lasting `stroke_s` seconds.
// Throws InvalidInputError for a non-positive duration or bad options.
std::vector<Waypoint> stroke_across_top(const TriangleBvh& surface, const WorkspaceMapping& mapping,
                                        double stroke_s, const StylusPathOptions& options = {});

// The recorded strokes' samples in time, pressed; a lift between strokes.
// Times start at approach_s. Throws InvalidInputError for an empty session.
std::vector<Waypoint> replay_path(const std::vector<Stroke>& strokes, const TriangleBvh& surface,
                                  const WorkspaceMapping& mapping,
                                  const StylusPathOptions& options = {});

}  // namespace shotpaint::haptics
