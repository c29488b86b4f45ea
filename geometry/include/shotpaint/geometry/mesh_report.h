// What a user needs to know about a mesh before painting it.
#pragma once

#include <cstddef>

#include "shotpaint/geometry/triangle_mesh.h"

namespace shotpaint {

struct MeshReport {
  std::size_t triangles = 0;
  std::size_t vertices = 0;            // vertices used by at least one triangle
  std::size_t components = 0;          // edge-connected components of triangles
  std::size_t boundary_edges = 0;      // edges used by exactly one triangle
  std::size_t non_manifold_edges = 0;  // edges used by three or more triangles
  std::size_t degenerate_faces = 0;    // repeated vertex index or zero area
  std::size_t t_junctions = 0;         // vertices lying inside another triangle's edge
  bool closed = false;                 // no boundary and no non-manifold edge
  double area = 0.0;
  Box3 bounds;
};

// Counts the above. T-junctions are found by testing boundary edges against
// the vertices near them (exact collinearity within 1e-9 of the edge length).
// Throws InvalidInputError for a corner index out of range or a non-finite position.
MeshReport analyze_mesh(const TriangleMesh& mesh);

}  // namespace shotpaint
