// Putting a curve onto the surface: every point moves to its closest point
// on the mesh (a real closest-point query, not the paper's formula), and
// segments are split until each one stays within a tolerance of the surface
// along its whole length, not only at its ends.
#pragma once

#include <cstddef>
#include <vector>

#include "shotpaint/geometry/triangle_bvh.h"

namespace shotpaint {

struct ProjectionOptions {
  // Largest allowed distance between the surface and any point of a segment,
  // in model units. Must be positive.
  double tolerance = 1e-3;
  // A segment is split at most this many times (halvings) before giving up.
  std::size_t max_depth = 20;
};

struct ProjectedCurve {
  std::vector<Vec3> points;         // on the surface; closed curves do not repeat the first
  double max_surface_distance = 0;  // measured over every segment, not just points
};

// Projects `points` onto the mesh behind `bvh` and densifies. Throws
// InvalidInputError for a non-positive tolerance or non-finite points.
ProjectedCurve project_onto_surface(const TriangleBvh& bvh, const std::vector<Vec3>& points,
                                    bool closed, const ProjectionOptions& options);

// Largest distance from segment [a, b] to the surface, estimated by sampling
// the segment finely enough for `tolerance` (used to report and to test).
double segment_surface_distance(const TriangleBvh& bvh, const Vec3& a, const Vec3& b,
                                double tolerance);

}  // namespace shotpaint
