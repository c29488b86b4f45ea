// Region boundaries of a painted leaf mesh: every edge whose two triangles
// carry different materials, chained into polylines. Chains are cut at
// junctions (vertices where three or more materials meet, or where more than
// two boundary edges of one material pair meet) and at mesh borders, so each
// curve separates exactly two materials and its ends stay fixed for smoothing.
#pragma once

#include <cstdint>
#include <vector>

#include "shotpaint/geometry/paint/leaf_mesh.h"

namespace shotpaint {

// How a curve's end is held in place.
enum class CurveEnd : std::uint8_t {
  kClosed,    // the curve is a closed loop: no end
  kJunction,  // three or more materials meet there (or several curves of one pair)
  kBorder,    // the boundary runs into a mesh border (an open part); a vertex
              // that is both a junction and on the border counts as kJunction
};

struct BoundaryCurve {
  // Leaf-mesh vertex ids in order. A closed curve does not repeat its first
  // vertex at the end.
  std::vector<std::uint32_t> vertices;
  std::vector<Vec3> points;  // their positions
  bool closed = false;
  // Walking from vertices[0] onwards, seen from outside (against the triangle
  // winding's normal), `left` is the material on the left-hand side. Curves
  // are directed so that left > right: a region painted on material 0 is
  // circled counter-clockwise, a hole in it clockwise.
  Material left = 0;
  Material right = 0;
  CurveEnd start = CurveEnd::kClosed;
  CurveEnd end = CurveEnd::kClosed;
};

// Traces every boundary between two materials. Curves come out in a
// deterministic order (by their smallest vertex id). Throws TopologyError when
// an edge is shared by more than two triangles in a way that makes the sides
// ambiguous (not all of one material; or two triangles of different materials
// running it the same way), naming the edge's vertices; InvalidInputError when
// the materials do not match the triangles or an index is out of range.
std::vector<BoundaryCurve> trace_boundaries(const LeafMesh& leaves);

}  // namespace shotpaint
