// Inside the B-rep translation units only: a smooth boundary curve found on
// the tessellation, turned into edges lying exactly on the part's faces.
#pragma once

#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <vector>

#include "shotpaint/export/cad/brep_part.h"
#include "shotpaint/export/cad/brep_tessellation.h"
#include "shotpaint/geometry/boundary/boundary_curves.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"

namespace shotpaint {

// A part with every closed (periodic) face cut in two across its seam, so
// that a curve round it crosses ordinary edges between two faces instead of
// one face's seam. The pieces keep their faces' surfaces, so (u, v) carry
// over. `pieces[f]` lists the divided part's faces (0-based) that face f of
// the original became.
struct DividedPart {
  BrepPart part;
  std::vector<std::vector<std::uint32_t>> pieces;
};
DividedPart divide_closed_faces(const BrepPart& part);

struct CurveOnPart {
  std::vector<TopoDS_Edge> edges;  // in curve order; each on one face
  // The whole (closed) curve runs along edges the part has already: there is
  // nothing to imprint.
  bool on_edges = false;
};

// Maps every point of `curve` (on the tessellation, found with `bvh` over
// `mesh.mesh`) onto its B-rep face, cuts the curve where it passes from one
// face to a neighbour (at the shared edge, through its p-curves), and
// interpolates each run as a 2D B-spline in the face's (u, v): the edges lie
// on the surfaces exactly. A curve crossing a periodic face's seam is cut
// there the same way (the seam edge's two p-curves). Stretches that run
// along one of the part's edges, within half the traced staircase's edge
// length, for three times that along it and crossing it on the way (a
// zigzag across it), are put on that edge: no new edge is
// made along them, and the runs beside them end exactly on it. Throws TopologyError
// naming the curve and the faces when it passes between faces that share no
// edge.
// With `divided`, the edges are made on its faces instead (each point goes to
// the piece of its face that holds its (u, v)).
CurveOnPart curve_on_part(const BrepPart& part, const TessellatedPart& mesh, const TriangleBvh& bvh,
                          const SmoothBoundary& curve, std::size_t index,
                          const DividedPart* divided = nullptr);

// Only the curve's points moved onto the exact faces (what a cut-through
// sweep needs): no edges are made. Throws TopologyError like curve_on_part.
std::vector<Vec3> curve_points_on_part(const BrepPart& part, const TessellatedPart& mesh,
                                       const TriangleBvh& bvh, const SmoothBoundary& curve,
                                       std::size_t index);

}  // namespace shotpaint
