// Putting a polyline onto the surface exactly: every point moves to its
// closest point on the mesh, and points are added where the polyline crosses
// mesh edges, so that each segment lies in one triangle (on the surface to
// rounding). See docs/boundaries.md, "How it works", step 6.
#pragma once

#include <cstddef>
#include <vector>

#include "shotpaint/geometry/paint/triangle_bvh.h"

namespace shotpaint {

struct ProjectionOptions {
  // Only for a segment the walk could not resolve (see max_depth): it is
  // measured with segment_surface_distance at this tolerance, in model units.
  // Must be positive.
  double tolerance = 1e-3;
  // A segment whose ends lie in triangles sharing no edge is halved at most
  // this many times; then it goes through a vertex both triangles share, or
  // is kept straight and measured.
  std::size_t max_depth = 20;
};

struct ProjectedCurve {
  std::vector<Vec3> points;  // on the surface; closed curves do not repeat the first
  // Largest distance of a point from its triangle's plane, and of any
  // measured (unresolved) segment from the surface.
  double max_surface_distance = 0;
};

// Projects `points` onto the mesh behind `bvh`; the projected input points
// are all kept, in order (consecutive duplicates dropped), with edge crossings
// between them. Throws InvalidInputError for an empty list, a non-finite
// point, a non-positive tolerance or a mesh without triangles.
ProjectedCurve project_onto_surface(const TriangleBvh& bvh, const std::vector<Vec3>& points,
                                    bool closed, const ProjectionOptions& options);

// Largest distance from segment [a, b] to the surface, estimated by sampling
// it about tolerance/2 apart (4 to 64 intervals); used to report and to test.
double segment_surface_distance(const TriangleBvh& bvh, const Vec3& a, const Vec3& b,
                                double tolerance);

}  // namespace shotpaint
