// From a painting to smooth region boundaries lying on the part: trace the
// boundaries, fit Catmull-Rom key points to where the tool's edge must have
// run (between the staircase and the unpainted leaves beyond it), and put the
// spline on the surface exactly (mesh-painting paper, section 5; see
// docs/boundaries.md). Curve ends (junctions, borders) stay where they were.
#pragma once

#include <cstddef>
#include <vector>

#include "shotpaint/geometry/boundary/boundary_trace.h"
#include "shotpaint/geometry/boundary/catmull_rom.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"

namespace shotpaint {

// Which side of a curve the brush painted. The sphere tool paints a leaf only
// when all three corners are inside it, so the tool's edge runs through the
// row of leaves just outside the painted ones, not along the staircase
// between them: the curve is put halfway across that row.
enum class PaintedSide {
  kLeft,     // the curve's left material (the higher one) was painted over the right
  kRight,    // the right (lower) material was painted over the left, e.g. erasing
  kUnknown,  // follow the staircase itself
};

struct BoundaryOptions {
  // Key-point spacing along each traced curve, in model units; 0 picks
  // `auto_spacing_edges` times the curve's mean traced edge length (4 kept
  // the tests' curves within 0.25 d' of the exact circles; 3 did not).
  double spacing = 0.0;
  double auto_spacing_edges = 4.0;
  CatmullRomKind kind = CatmullRomKind::kCentripetal;
  std::size_t samples_per_segment = 8;
  // The result lies on the surface to rounding where it crosses triangles
  // sharing edges; this tolerance (0: 1e-6 of the part's bounding-box
  // diagonal) only sets how finely a segment that could not be resolved that
  // way is sampled to measure it.
  double surface_tolerance = 0.0;
  PaintedSide painted_side = PaintedSide::kLeft;
  // Where the boundary runs along a fold of the surface sharper than this
  // (the two leaves beside a traced edge meet at more than this angle
  // between their normals, over at least two edges in a row), it stays on
  // the fold: a region filled up to a CAD part's edge ends on that edge.
  // The rest of the curve is smoothed between the folds' ends. 180 turns
  // it off. Above the tessellation's own angles (BRepMesh's default 0.5 rad).
  double crease_angle_deg = 45.0;
};

struct SmoothBoundary {
  BoundaryCurve traced;      // the raw staircase, as traced
  std::vector<Vec3> points;  // smoothed, projected, densified; closed: first not repeated
  double length = 0.0;       // closing segment included when closed
  double max_surface_distance = 0.0;
  double max_raw_distance = 0.0;  // largest distance of `points` from the traced polyline
  // The smooth curve crossed itself (a tight bend moved out by painted_side,
  // or a neck narrower than the key spacing), so this one follows the
  // staircase instead: smoothed along it where that is clean, else the traced
  // edges themselves.
  bool on_staircase = false;
  // Traced edges kept as they are because they run along a fold sharper
  // than BoundaryOptions::crease_angle_deg.
  std::size_t edges_on_folds = 0;
};

// Throws InvalidInputError for a spacing, factor or tolerance that is
// negative or not finite (or no spacing with a zero factor), a crease angle
// outside (0, 180], and whatever
// trace_boundaries throws. `surface` must be built over
// the same surface as `leaves` (the base mesh is enough: leaves lie on it).
std::vector<SmoothBoundary> smooth_boundaries(const LeafMesh& leaves, const TriangleBvh& surface,
                                              const BoundaryOptions& options = {});

}  // namespace shotpaint
