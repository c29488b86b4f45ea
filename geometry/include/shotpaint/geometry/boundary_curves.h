// From a painting to smooth region boundaries lying on the part: trace the
// boundaries, smooth each with Catmull-Rom through key points, put the result
// on the surface with closest-point projection and densify it (mesh-painting
// paper, section 5). Curve ends (junctions, borders) stay where they were.
#pragma once

#include <cstddef>
#include <vector>

#include "shotpaint/geometry/boundary_trace.h"
#include "shotpaint/geometry/catmull_rom.h"
#include "shotpaint/geometry/triangle_bvh.h"

namespace shotpaint {

struct BoundaryOptions {
  // Key-point spacing along each traced curve, in model units; 0 picks
  // `auto_spacing_edges` times the curve's mean traced edge length.
  double spacing = 0.0;
  double auto_spacing_edges = 4.0;
  CatmullRomKind kind = CatmullRomKind::kCentripetal;
  std::size_t samples_per_segment = 8;
  // Largest distance of any point of the result from the surface; 0 means
  // 1e-6 of the part's bounding-box diagonal.
  double surface_tolerance = 0.0;
};

struct SmoothBoundary {
  BoundaryCurve traced;       // the raw staircase, as traced
  std::vector<Vec3> points;   // smoothed, projected, densified; closed: first not repeated
  double length = 0.0;        // closing segment included when closed
  double max_surface_distance = 0.0;
  double max_raw_distance = 0.0;  // largest distance of `points` from the traced polyline
};

// Throws InvalidInputError for a spacing or tolerance that is negative or not
// finite, and whatever trace_boundaries throws. `surface` must be built over
// the same surface as `leaves` (the base mesh is enough: leaves lie on it).
std::vector<SmoothBoundary> smooth_boundaries(const LeafMesh& leaves, const TriangleBvh& surface,
                                              const BoundaryOptions& options = {});

}  // namespace shotpaint
