// Cut-through geometry (plain, no CGAL): which closed boundary curves bound
// which painted region, the direction each region is swept along, and the
// closed tube a curve sweeps out along it.
#pragma once

#include <vector>

#include "shotpaint/geometry/boundary/boundary_curves.h"
#include "shotpaint/geometry/materials.h"
#include "shotpaint/geometry/paint/leaf_mesh.h"

namespace shotpaint {

// One painted region seen along its sweep direction: the part of the volume
// inside the outer loop's tube and outside its holes' tubes; with no outer
// loop (the region covers all of the surface but its holes), the volume
// outside the holes' tubes. Loops are the painted mesh's own border between
// the curve's two materials, so a tube meets the surface along existing edges.
struct CutRegion {
  Material material = 0;
  int outer_curve = -1;          // index into the curves, -1: none
  std::vector<Vec3> outer;       // empty when there is no outer loop
  std::vector<int> hole_curves;  // indices into the curves
  std::vector<std::vector<Vec3>> holes;
  Vec3 direction = Vec3::UnitZ();  // unit
};

// Groups the curves of `painted` (after repainting to them) into regions, in
// descending material order, so a region painted inside another is cut
// first. A curve is a hole when its region (its `left` material) lies
// outside it seen along the sweep. The direction is `direction` when
// non-zero, else the region's area-weighted mean normal: by Stokes' theorem,
// the sum of its border loops' vector areas. Throws InvalidInputError for no
// curves, an open curve, a curve no border of `painted` follows, or a loop
// enclosing no area seen along its direction (then a cut direction is needed).
std::vector<CutRegion> plan_cut_regions(const std::vector<SmoothBoundary>& curves,
                                        const LeafMesh& painted, const Vec3& direction,
                                        const MaterialTable& materials);

// The closed, outward tube swept by the closed loop `loop` along the unit
// `direction`: walls through the loop's points (so it meets the part's
// surface along the loop exactly) between flat caps at heights `low` and
// `high` (p . direction), cut into layers at most `layer` high. Throws
// InvalidInputError when the loop seen along the direction is not a simple
// polygon, or reaches past a cap.
TriangleMesh build_sweep_tube(const std::vector<Vec3>& loop, const Vec3& direction, double low,
                              double high, double layer);

}  // namespace shotpaint
