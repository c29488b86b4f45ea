#include "shotpaint/export/cad/split_painted_part.h"

#include <algorithm>
#include <cstdio>

#include "shotpaint/geometry/errors.h"
#include "shotpaint/geometry/paint/triangle_bvh.h"

namespace shotpaint {
namespace {

std::string number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

// The largest distance of a point of `points` from `surface`.
double farthest_from(const std::vector<Vec3>& points, const TriangleBvh& surface) {
  double most = 0.0;
  for (const Vec3& p : points) {
    const SurfaceHit hit = surface.closest_point(p);
    most = std::max(most, hit.found() ? hit.distance : std::numeric_limits<double>::infinity());
  }
  return most;
}

}  // namespace

void require_painting_on_part(const PaintedMesh& painting, const TessellatedPart& part,
                              const std::string& what, const std::string& part_name) {
  const TriangleMesh& painted = painting.base();
  if (painted.positions == part.mesh.positions && painted.triangles == part.mesh.triangles) return;
  const double tolerance = 2.0 * part.linear_deflection + 1e-6 * bounding_box(part.mesh).diagonal();
  const double from_part = farthest_from(painted.positions, TriangleBvh(part.mesh));
  const double from_painting = farthest_from(part.mesh.positions, painting.surface());
  if (from_part <= tolerance && from_painting <= tolerance) return;
  const std::string how =
      from_part > tolerance
          ? "a point of the painting is " + number(from_part) + " from the part's surface"
          : "a point of the part is " + number(from_painting) + " from the painting's surface";
  throw InvalidInputError(what + ": the painting lies elsewhere than " + part_name + " (" + how +
                          ", more than " + number(tolerance) +
                          "); paint a tessellation of this part");
}

PaintedPartSplit split_painted_part(const BrepPart& part, const TessellatedPart& mesh,
                                    PaintedMesh& painting, const MaterialTable& materials,
                                    const SplitOptions& options,
                                    const PaintingBoundaryOptions& boundaries) {
  require_painting_on_part(painting, mesh, "split", "the part");
  PaintedPartSplit out;
  out.boundaries = smooth_painting_boundaries(painting, boundaries, options.on_step);
  out.split =
      split_part(part, mesh, out.boundaries.leaves, out.boundaries.curves, materials, options);
  return out;
}

}  // namespace shotpaint
