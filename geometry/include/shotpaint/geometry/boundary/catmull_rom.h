// Smoothing of a traced boundary: key points taken along a polyline at a
// chosen spacing (ends and junctions always kept), and a Catmull-Rom spline
// through them, sampled densely. The uniform form uses the tangent
// (P[i+1] - P[i-1]) / 2 as in the mesh-painting paper; the centripetal form
// (alpha = 1/2) never forms cusps or self-intersections on uneven spacing.
#pragma once

#include <cstddef>
#include <vector>

#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

enum class CatmullRomKind { kUniform, kCentripetal };

struct SmoothingOptions {
  // Distance between key points along the polyline, in model units. Must be
  // positive and finite.
  double spacing = 1.0;
  CatmullRomKind kind = CatmullRomKind::kCentripetal;
  // Points generated per spline segment between two key points (>= 1).
  std::size_t samples_per_segment = 8;
};

// Key points of a polyline: its first and last point (for an open one) and
// points spaced `spacing` apart by arc length in between; a closed polyline
// (first point not repeated) gets evenly spaced points around the loop, at
// least 3. Throws InvalidInputError for a spacing that is not positive.
std::vector<Vec3> key_points(const std::vector<Vec3>& polyline, bool closed, double spacing);

// The spline through `keys`, sampled `samples_per_segment` times per segment.
// It passes through every key point; an open one starts and ends at the first
// and last key (end tangents from mirrored phantom points). A closed result
// does not repeat its first point.
std::vector<Vec3> catmull_rom(const std::vector<Vec3>& keys, bool closed,
                              const SmoothingOptions& options);

// key_points + catmull_rom.
std::vector<Vec3> smooth_polyline(const std::vector<Vec3>& polyline, bool closed,
                                  const SmoothingOptions& options);

}  // namespace shotpaint
